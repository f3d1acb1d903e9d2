blocks:
  c:
    type: Concat
    params: {sizes: [100000000, 1]}

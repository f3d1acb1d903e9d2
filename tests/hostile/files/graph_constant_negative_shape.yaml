blocks:
  c:
    type: Constant
    params: {shape: [3, -1]}

blocks:
  s: {type: Product, params: {n: 0}}

blocks:
  s: {type: Sum, params: {n: 1000000000}}

blocks:
  c:
    type: Constant
    params: {value: 1.0, shape: [100000, 100000]}

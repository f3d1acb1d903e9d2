blocks:
  c:
    type: Constant
    params: {shape: [true, 2]}

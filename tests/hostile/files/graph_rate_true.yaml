blocks:
  g: {type: Constant, rate: true}

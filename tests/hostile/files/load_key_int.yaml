blocks:
  1: {type: Constant}

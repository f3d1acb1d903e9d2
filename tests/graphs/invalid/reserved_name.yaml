blocks:
  inputs: {type: Constant}

blocks:
  drive: {type: Constant}

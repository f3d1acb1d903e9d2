blocks:
  [drive]: {type: Constant}

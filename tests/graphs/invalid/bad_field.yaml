blocks:
  drive:
    type: Constant
    prams: {value: 1.0}

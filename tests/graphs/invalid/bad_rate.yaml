blocks:
  drive:
    type: Constant
    rate: 0

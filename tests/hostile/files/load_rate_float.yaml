blocks:
  drive:
    type: Constant
    rate: 2.5

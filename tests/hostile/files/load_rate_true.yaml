blocks:
  drive:
    type: Constant
    rate: true

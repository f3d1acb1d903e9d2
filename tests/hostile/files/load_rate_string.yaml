blocks:
  drive:
    type: Constant
    rate: '4'

blocks:
  drive:
    type: Constant
    params:
      value: fast

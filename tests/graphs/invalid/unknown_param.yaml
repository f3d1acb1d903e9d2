blocks:
  drive:
    type: Constant
    params: {valeu: 1.0}

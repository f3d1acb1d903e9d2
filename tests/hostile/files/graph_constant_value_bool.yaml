blocks:
  c:
    type: Constant
    params: {value: true}

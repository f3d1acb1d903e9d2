blocks:
  det:
    type: Constant
    params: {value: 1.0, on: 0.5}

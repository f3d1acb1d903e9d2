dt: -0.01
blocks:
  drive: {type: Constant, params: {value: 1.0}}

dt: .inf
blocks:
  drive: {type: Constant, params: {value: 1.0}}

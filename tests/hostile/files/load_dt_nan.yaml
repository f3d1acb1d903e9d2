dt: .nan
blocks:
  drive: {type: Constant, params: {value: 1.0}}

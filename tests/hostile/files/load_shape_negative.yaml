inputs:
  x: {shape: [-3]}
blocks:
  drive: {type: Constant, params: {value: 1.0}}

inputs:
  x: {shape: [true]}
blocks:
  drive: {type: Constant, params: {value: 1.0}}

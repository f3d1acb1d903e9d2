blocks:
  drive: {type: Constant, params: {value: 1.0, shape: [3]}}
  gain:
    type: Gain
    inputs: {u: drive.y}

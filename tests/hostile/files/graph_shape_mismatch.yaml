blocks:
  v: {type: Constant, params: {shape: [2]}}
  g:
    type: Gain
    params: {shape: [3]}
    inputs: {u: v.y}

blocks:
  src: {type: Constant}
  g:
    type: Gain
    inputs: {u: src.y.z}

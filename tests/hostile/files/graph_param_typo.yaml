blocks:
  src: {type: Constant}
  gain:
    type: Gain
    params: {kk: 2.0}
    inputs: {u: src.y}

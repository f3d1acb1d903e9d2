blocks:
  src: {type: Constant}
  gain:
    type: Gain
    params: {k: 1e999}
    inputs: {u: src.y}

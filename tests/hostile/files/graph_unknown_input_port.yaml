blocks:
  src: {type: Constant}
  g:
    type: Gain
    inputs: {uu: src.y}

blocks:
  src: {type: Constant}
outputs:
  y: src.y.z

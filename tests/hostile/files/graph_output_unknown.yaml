blocks:
  src: {type: Constant}
outputs:
  y: nope.y

blocks:
  src: {type: Constant}
outputs:
  y: src

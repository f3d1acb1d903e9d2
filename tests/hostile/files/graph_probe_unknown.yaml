blocks:
  src: {type: Constant}
probes: [src.y, nosuch.y]

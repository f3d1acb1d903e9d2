blocks:
  src: {type: Constant}
probes: [src]

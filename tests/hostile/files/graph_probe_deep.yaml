blocks:
  src: {type: Constant}
probes: [a.a.a]

blocks:
  drive: {type: Constant}
probes: [driev.*]

blocks:
  g: {type: Gain}

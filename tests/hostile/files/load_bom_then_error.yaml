blocks:
  drive: {type: Nope}

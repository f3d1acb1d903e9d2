blocks:
  drive: *nope

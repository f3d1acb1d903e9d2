blocks:
  drive: {type: ":X"}

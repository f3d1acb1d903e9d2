blocks:
  drive: {type: ".rel:X"}

blocks:
  drive: {type: Constant}  # bell 

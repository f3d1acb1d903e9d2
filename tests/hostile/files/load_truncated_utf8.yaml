blocks:
  drive: {type: Constant}
# ends inside a character â‚
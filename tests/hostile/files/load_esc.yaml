# a terminal escape: [31m red
blocks:
  drive: {type: Constant}

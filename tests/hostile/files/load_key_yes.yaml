blocks:
  yes: {type: Constant}

blocks:
  drive: {<<: 5, type: Constant}

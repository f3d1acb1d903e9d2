blocks:
  drive: {type: 'Constant}

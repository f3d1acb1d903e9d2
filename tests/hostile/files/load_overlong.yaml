blocks:
  drive: {type: Constant, doc: 'À¯'}

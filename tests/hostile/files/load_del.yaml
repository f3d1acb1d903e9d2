blocks:
  drive: {type: Constant, doc: 'ab'}

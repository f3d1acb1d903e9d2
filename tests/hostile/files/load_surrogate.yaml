blocks:
  drive: {type: Constant, doc: 'í €'}

# café, saved as Latin-1
blocks:
  drive: {type: Constant, doc: 'café'}

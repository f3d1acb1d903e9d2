blocks: &b
  drive: {type: Constant, doc: *b}

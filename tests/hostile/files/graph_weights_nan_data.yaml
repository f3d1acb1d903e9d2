weights:
  IM: 0.1
  GR: .nan

blocks:
  ~: {type: Constant}

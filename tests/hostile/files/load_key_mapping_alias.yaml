blocks:
  base: &m {type: Constant}
  *m : {type: Constant}

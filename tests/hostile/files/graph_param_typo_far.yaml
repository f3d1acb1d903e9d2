blocks:
  c:
    type: Constant
    params: {zzz: 1}

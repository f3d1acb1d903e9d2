blocks:
  p: {type: Constant, params: {value: 4, dtype: int64}}
  cpg:
    type: ChaosCPG
    params: {lock_tol: 0}
    inputs: {p: p.y}

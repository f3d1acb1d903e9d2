blocks:
  p: {type: Constant, params: {value: 4, dtype: int64}}
  cpg:
    type: ChaosCPG
    params: {lam: .nan}
    inputs: {p: p.y}

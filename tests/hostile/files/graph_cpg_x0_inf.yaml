blocks:
  p: {type: Constant, params: {value: 4, dtype: int64}}
  cpg:
    type: ChaosCPG
    params: {x0: [0.1, .inf]}
    inputs: {p: p.y}

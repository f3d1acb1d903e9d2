inputs:
  p: {dtype: int64, default: 4.5}
blocks:
  cpg: {type: ChaosCPG, inputs: {p: inputs.p}}

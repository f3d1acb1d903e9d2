inputs:
  level: {dtype: float64, default: high}
blocks:
  g: {type: Gain, inputs: {u: inputs.level}}

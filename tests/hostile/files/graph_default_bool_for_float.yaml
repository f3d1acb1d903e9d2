inputs:
  level: {dtype: float64, default: true}
blocks:
  g: {type: Gain, inputs: {u: inputs.level}}

inputs:
  level: {default: high}
blocks:
  g: {type: Gain, inputs: {u: inputs.level}}

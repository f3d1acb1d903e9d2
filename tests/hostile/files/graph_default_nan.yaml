inputs:
  level:
    default: .nan
blocks:
  g: {type: Gain, inputs: {u: inputs.level}}

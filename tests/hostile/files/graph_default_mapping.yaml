inputs:
  level: {default: {a: 1}}
blocks:
  g: {type: Gain, inputs: {u: inputs.level}}

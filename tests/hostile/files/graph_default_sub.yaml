name: with_default
inputs:
  x: {default: high}
blocks:
  gain:
    type: Gain
    inputs: {u: inputs.x}

name: boundary
inputs:
  x: {}
outputs:
  y: gain.y
blocks:
  gain:
    type: Gain
    inputs: {u: inputs.x}

inputs:
  v: {shape: [2], default: [1.0, 2.0, 3.0]}
blocks:
  g: {type: Gain, params: {shape: [2]}, inputs: {u: inputs.v}}

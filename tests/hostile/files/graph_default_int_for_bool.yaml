inputs:
  enable: {dtype: bool, default: 1}
blocks:
  g: {type: Gain, inputs: {u: inputs.enable}}

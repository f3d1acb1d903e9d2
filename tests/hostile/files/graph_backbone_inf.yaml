inputs:
  m: {shape: [18]}
blocks:
  joints:
    type: JointMapping
    params: {backbone: .inf}
    inputs: {m: inputs.m}

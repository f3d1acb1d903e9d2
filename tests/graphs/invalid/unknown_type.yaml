blocks:
  drive: {type: Constant}
  neuron:
    type: TanhNeurom
    inputs: {x: drive.y}

blocks:
  drive: {type: Constant}
  neuron:
    type: TanhNeuron
    inputs: {z: drive.y}

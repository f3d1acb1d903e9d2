blocks:
  drive: {type: Constant}
  neuron: {type: TanhNeuron, inputs: {x: drive.y}}
  neuron: {type: SigmoidNeuron, inputs: {x: drive.y}}

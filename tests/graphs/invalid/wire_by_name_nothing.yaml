blocks:
  drive: {type: Constant}
  neuron: {type: TanhNeuron, inputs: {x: drive.y, "*": drive}}

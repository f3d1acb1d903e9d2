blocks:
  drive: {type: Constant}
  neuron: {type: TanhNeuron, inputs: {"*": drvie}}

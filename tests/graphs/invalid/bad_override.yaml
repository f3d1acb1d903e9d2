blocks:
  drive: {type: Constant}
  pair:
    graph: ../valid/neuron_pair.yaml
    params: {n1.w: strong}
    inputs: {drive: drive.y}

blocks:
  drive: {type: Constant}
  pair:
    graph: ../valid/neuron_pair.yaml
    inputs: {drvie: drive.y}

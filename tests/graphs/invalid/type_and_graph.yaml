blocks:
  drive:
    type: Constant
    graph: ../valid/neuron_pair.yaml

blocks:
  pair:
    graph: ../valid/neuron_pair.yaml

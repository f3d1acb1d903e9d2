blocks:
  lrn:
    type: LearningNeuron
    params: {sensors: [IM, GR], weights_file: graph_no_such_weights.yaml}

blocks:
  lrn:
    type: LearningNeuron
    params: {sensors: [IM, GR], weights_file: graph_weights_binary_data.yaml}

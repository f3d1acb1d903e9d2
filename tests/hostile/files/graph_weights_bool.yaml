blocks:
  lrn:
    type: LearningNeuron
    params: {sensors: [IM, GR], weights_file: graph_weights_bool_data.yaml}

blocks:
  lrn:
    type: LearningNeuron
    params: {sensors: [IM, GR], weights_file: graph_weights_list_data.yaml}

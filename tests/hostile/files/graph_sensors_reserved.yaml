blocks:
  lrn:
    type: LearningNeuron
    params: {sensors: [IM, e]}

blocks:
  lrn:
    type: LearningNeuron
    params: {sensors: [IM, GR], eligibility: 16777216}

blocks:
  d:
    type: DelayLine
    params: {tau: 1000000000}

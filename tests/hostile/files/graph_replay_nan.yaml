blocks:
  r:
    type: Replay
    params:
      data: [0.5, .nan, 1.0]

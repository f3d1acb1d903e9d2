blocks:
  r:
    type: Replay
    params:
      data: [a, b]

blocks:
  r:
    type: Replay
    params:
      data: [true, false]

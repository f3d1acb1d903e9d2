blocks:
  r:
    type: Replay
    params:
      data: []

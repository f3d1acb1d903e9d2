blocks:
  r:
    type: Replay
    params:
      data: [[1, 2], [3]]

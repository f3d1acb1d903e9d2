blocks:
  r:
    type: Replay
    params:
      data: [[1.0, 2.0], "ab"]

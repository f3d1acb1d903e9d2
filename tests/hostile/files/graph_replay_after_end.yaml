blocks:
  r:
    type: Replay
    params: {data: [1, 2], after_end: forever}

blocks:
  r:
    type: Replay
    params: {data: [1, 2], file: x.npz, key: a.y}

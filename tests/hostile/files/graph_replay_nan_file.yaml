blocks:
  r:
    type: Replay
    params: {file: graph_replay_nan_data.npz, key: a.y}

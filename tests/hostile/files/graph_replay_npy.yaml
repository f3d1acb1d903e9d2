blocks:
  r:
    type: Replay
    params: {file: graph_replay_single_data.npy, key: a.y}

blocks:
  r:
    type: Replay
    params: {file: graph_replay_flat_data.npz, key: a.y}

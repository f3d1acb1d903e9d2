blocks:
  r:
    type: Replay
    params: {file: graph_replay_truncated_data.npz, key: a.y}

blocks:
  r:
    type: Replay
    params: {file: graph_replay_good_data.npz, key: b.y}

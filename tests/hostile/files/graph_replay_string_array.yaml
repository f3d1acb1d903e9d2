blocks:
  r:
    type: Replay
    params: {file: graph_replay_strings_data.npz, key: a.y}

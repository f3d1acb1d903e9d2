blocks:
  r:
    type: Replay
    params: {file: graph_replay_not_npz.yaml, key: a.y}

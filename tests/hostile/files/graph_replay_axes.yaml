blocks:
  r:
    type: Replay
    params:
      file: graph_replay_axes_data.npz
      key: a.y

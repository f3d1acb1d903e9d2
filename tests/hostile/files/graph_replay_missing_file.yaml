blocks:
  r:
    type: Replay
    params: {file: graph_no_such_recording.npz, key: a.y}

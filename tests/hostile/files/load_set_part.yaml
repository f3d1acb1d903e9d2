# a subgraph the load_set_* cases include (no case of its own)
blocks:
  drive: {type: Constant, params: {value: 1.0}}
outputs:
  y: drive.y

blocks:
  flag: {type: Constant, params: {value: 1, dtype: bool}}
  outer:
    graph: graph_boundary_outer_sub.yaml
    inputs: {x: flag.y}

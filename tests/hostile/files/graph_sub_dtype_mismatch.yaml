blocks:
  count: {type: Constant, params: {value: 3, dtype: int64}}
  sub:
    graph: graph_boundary_sub.yaml
    inputs: {x: count.y}

blocks:
  src: {type: Constant}
  sub:
    graph: graph_boundary_sub.yaml
    rate: 4
    inputs: {x: src.y}

blocks:
  src: {type: Constant}
  sub:
    graph: graph_boundary_sub.yaml
    params: {gain.k: .nan}
    inputs: {x: src.y}

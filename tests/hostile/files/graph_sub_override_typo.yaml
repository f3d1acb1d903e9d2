blocks:
  src: {type: Constant}
  sub:
    graph: graph_boundary_sub.yaml
    params: {gain.kk: 2}
    inputs: {x: src.y}

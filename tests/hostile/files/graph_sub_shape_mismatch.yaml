blocks:
  vec: {type: Constant, params: {shape: [3]}}
  sub:
    graph: graph_boundary_sub.yaml
    inputs: {x: vec.y}

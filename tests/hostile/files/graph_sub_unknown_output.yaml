blocks:
  src: {type: Constant}
  sub:
    graph: graph_boundary_sub.yaml
    inputs: {x: src.y}
  g: {type: Gain, inputs: {u: sub.z}}

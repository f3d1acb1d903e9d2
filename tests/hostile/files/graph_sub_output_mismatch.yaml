blocks:
  src: {type: Constant}
  sub:
    graph: graph_boundary_sub.yaml
    inputs: {x: src.y}
  cpg: {type: ChaosCPG, inputs: {p: sub.y}}

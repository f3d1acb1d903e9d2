name: outer
inputs:
  x: {}
outputs:
  y: inner.y
blocks:
  inner:
    graph: graph_boundary_sub.yaml
    inputs: {x: inputs.x}

blocks:
  sub:
    graph: ""

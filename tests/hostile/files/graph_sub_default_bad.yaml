blocks:
  sub:
    graph: graph_default_sub.yaml

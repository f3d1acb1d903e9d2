blocks:
  sub:
    graph: load_empty.yaml

blocks:
  sub:
    graph: load_nowhere.yaml

blocks:
  pair:
    graph: no_such_file.yaml

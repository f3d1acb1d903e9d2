blocks:
  sub:
    graph: load_folder.yaml

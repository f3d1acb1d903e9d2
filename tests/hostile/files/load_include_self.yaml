blocks:
  me:
    graph: load_include_self.yaml

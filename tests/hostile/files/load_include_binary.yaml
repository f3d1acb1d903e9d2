blocks:
  sub:
    graph: load_binary_png.yaml

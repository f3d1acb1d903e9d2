blocks:
  pic:
    graph: picture.png

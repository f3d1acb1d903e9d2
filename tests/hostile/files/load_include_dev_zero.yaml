blocks:
  zero:
    graph: /dev/zero

blocks:
  mem:
    graph: /proc/meminfo

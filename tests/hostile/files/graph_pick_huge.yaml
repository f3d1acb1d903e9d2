blocks:
  p:
    type: Pick
    params: {size: 1000000000000, index: 0}

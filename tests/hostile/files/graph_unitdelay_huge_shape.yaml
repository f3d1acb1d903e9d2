blocks:
  d:
    type: UnitDelay
    params: {shape: [65536, 65536]}

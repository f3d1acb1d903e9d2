blocks:
  e:
    type: CurrentError
    params: {I_d: 1.0, window: 100000000}

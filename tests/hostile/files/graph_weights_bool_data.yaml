weights: {IM: true, GR: 0.5}

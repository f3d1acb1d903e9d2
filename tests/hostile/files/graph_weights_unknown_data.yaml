weights: {IM: 0.1, UD: 0.2}

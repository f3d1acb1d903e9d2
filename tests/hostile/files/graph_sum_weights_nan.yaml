blocks:
  src: {type: Constant}
  s:
    type: Sum
    params: {n: 2, weights: [1.0, .nan]}
    inputs: {in0: src.y, in1: src.y}

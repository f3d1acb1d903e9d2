blocks:
  src: {type: Constant}
  det:
    type: ThresholdDetector
    params: {as_bool: 1}
    inputs: {x: src.y}

blocks:
  src: {type: Constant}
  det:
    type: ThresholdDetector
    params: {threshold: -.inf}
    inputs: {x: src.y}

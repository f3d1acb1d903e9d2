blocks:
  src: {type: Constant}
  det:
    type: ThresholdDetector
    params: {as_bool: "yes"}
    inputs: {x: src.y}

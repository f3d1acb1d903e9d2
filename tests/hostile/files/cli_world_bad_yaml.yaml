name: broken
terrain:
  segments: [{kind: flat, length: 2.0}

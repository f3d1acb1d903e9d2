name: nan_world
terrain:
  x0: .nan
  segments: [{kind: flat, length: 2.0}]

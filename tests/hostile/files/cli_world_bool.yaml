name: bool_world
terrain:
  segments: [{kind: rough, length: 2.0, holes: true}]

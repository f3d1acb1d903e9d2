name: seed_world
terrain:
  seed: -1
  segments: [{kind: rough, length: 2.0}]

name: typo
terrian:
  segments: [{kind: flat, length: 2.0}]

name: bad_box
obstacles:
  - {position: [1.0, 0.0], size: [0.2, -0.1, 0.1]}

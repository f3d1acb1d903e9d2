name: scenario_obstacles
doc: >
  A box 0.7 m ahead, a little to the left, a second one further on to the right, and walls 1.1 m
  to either side (Table 1 "obstacles": orienting away, any gait). The robot has to turn away from
  the first box and walk past it.
obstacles:
  - {position: [0.7, 0.1], size: [0.12, 0.3, 0.2]}
  - {position: [1.8, -0.45], size: [0.15, 0.2, 0.2]}
  - {position: [1.5, 1.1], size: [5.0, 0.05, 0.2]}     # walls
  - {position: [1.5, -1.1], size: [5.0, 0.05, 0.2]}

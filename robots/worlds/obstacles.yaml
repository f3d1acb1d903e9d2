name: obstacles
doc: >
  Boxes ahead and to the sides, and barriers along the corridor (Table 1 "obstacles": orienting away).
obstacles:
  - {position: [0.8, 0.0], size: [0.1, 0.3, 0.2]}
  - {position: [1.6, 0.35], size: [0.15, 0.15, 0.2]}
  - {position: [2.2, -0.3], size: [0.15, 0.15, 0.2], yaw_deg: 30}
  - {position: [1.5, 0.9], size: [4.0, 0.05, 0.2]}     # barriers
  - {position: [1.5, -0.9], size: [4.0, 0.05, 0.2]}

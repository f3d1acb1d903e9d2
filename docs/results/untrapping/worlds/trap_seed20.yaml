name: trap_seed20
doc: |
  A leg caught in a hole (paper Fig. 3D, E; Table 1 "losing ground contact": chaos, self-untrapping). The right front foot R1 starts in a pit 8 x 8 cm wide and 10 cm deep whose rim is a kerb 2 cm thick standing 4.5 cm above the floor: the foot hangs in the pit without ground contact, and the kerb stands higher than a periodic swing lifts a foot pressed against a wall (1.8-3.6 cm for p = 4..9, against 5 cm in the open), so every stride of a periodic gait runs the foot into the same wall. The robot starts with the leg already caught, as the paper's Fig. 3D window does; the floor around is level (4 x 4 m) so that a freed robot walks away.
floor: {friction: 0.8, restitution: 0.0}
terrain:
  segments:
  - {kind: flat, length: 4.0}
  holes:
  - position: [0.22, -0.134]
    size: [0.08, 0.08]
    depth: 0.1
  x0: -2.0
  start_height: 0.0
  width: 4.0
  cell: 0.01
  seed: 0
obstacles:
- position: [0.27, -0.134]
  size: [0.02, 0.12, 0.0425]
  yaw_deg: 0.0
- position: [0.17, -0.134]
  size: [0.02, 0.12, 0.0425]
  yaw_deg: 0.0
- position: [0.22, -0.084]
  size: [0.08, 0.02, 0.0425]
  yaw_deg: 0.0
- position: [0.22, -0.184]
  size: [0.08, 0.02, 0.0425]
  yaw_deg: 0.0
lights: []
ambient_light: 0.0
predators: []
start:
  position: [-0.0035187845979174513, -0.0006216526431529253]
  yaw_deg: -1.5131212296942325

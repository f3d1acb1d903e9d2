name: trap_seed15
doc: |
  A leg in a hole (paper Fig. 3D, E; Table 1 "losing ground contact": chaos, self-untrapping): a square pit. At the start the right front foot R1 hangs in a pit 16 x 16 cm and 10 cm deep, 3 cm from its back edge. Why these numbers: on level floor R1's foot moves at most 11 cm forward of where it stands here in one swing (0.22-0.34 m ahead of the base, every gait p = 4-9) and the foot is 3 cm wide, so a swing from inside lands inside again: the leg is in a hole, not over a gap it steps across. 10 cm is far deeper than the leg reaches below the floor (its foot hangs at most 4 cm below it), so the foot never finds the bottom. The pit's inner edge (y = -0.054) stays clear of the left legs; the middle leg R2 walks into it too, as on real ground. No kerb: the rim is the floor's edge. The floor around is level (4 x 4 m), so a freed robot walks away.
floor: {friction: 0.8, restitution: 0.0}
terrain:
  segments:
  - {kind: flat, length: 4.0}
  holes:
  - position: [0.27, -0.134]
    size: [0.16, 0.16]
    depth: 0.1
  x0: -2.0
  start_height: 0.0
  width: 4.0
  cell: 0.01
  seed: 0
obstacles: []
lights: []
ambient_light: 0.0
predators: []
start:
  position: [0.003083893887442438, 0.00505307378137692]
  yaw_deg: -0.6223729688285733

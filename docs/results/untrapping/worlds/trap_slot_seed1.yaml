name: trap_slot_seed1
doc: |
  A leg in a hole (paper Fig. 3D, E): a narrow slot across the walking direction, a crack in the ground. R1's foot starts in a slot 6 cm long along x, 30 cm across (y = -0.29 .. 0.01) and 10 cm deep. Why these numbers: 6 cm is twice the foot's width, so the foot drops in and hangs free, but shorter than one swing (up to 11 cm forward), so a foot that lifts above the rim can step over the far edge; 30 cm spans the right side of the body from beyond R1's widest reach to the midline, so the leg cannot slide out sideways, while the left legs stay on the floor. 10 cm is far deeper than the leg reaches below the floor (its foot hangs at most 4 cm below it). The hind legs R2, R3 cross the slot as the robot walks on. The floor around is level (4 x 4 m).
floor: {friction: 0.8, restitution: 0.0}
terrain:
  segments:
  - {kind: flat, length: 4.0}
  holes:
  - position: [0.23, -0.14]
    size: [0.06, 0.3]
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
  position: [0.0001891459952041083, 0.007207419141214965]
  yaw_deg: -1.423361549121465

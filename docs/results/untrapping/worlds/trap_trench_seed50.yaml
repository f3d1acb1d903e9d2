name: trap_trench_seed50
doc: |
  A leg in a hole (paper Fig. 3D, E): a trench along the walking direction, a rut. R1's foot starts 3 cm from the back end of a trench 12 cm wide (y = -0.215 .. -0.095), 30 cm long along x and 10 cm deep. Why these numbers: walking, R1's foot sweeps an arc 0.21-0.30 m ahead of the base and 0.11-0.19 m to its right, so 12 cm (that sweep plus the foot's 3 cm width, centred on it) keeps the foot over the trench at every point of its stride: walking straight on, it hangs in the trench until the far end and must come out over the end wall or sideways; 30 cm is three of its strides (9 cm each). The middle and hind feet follow the same track into it. 10 cm is far deeper than the leg reaches below the floor (its foot hangs at most 4 cm below it). The floor around is level (4 x 4 m).
floor: {friction: 0.8, restitution: 0.0}
terrain:
  segments:
  - {kind: flat, length: 4.0}
  holes:
  - position: [0.34, -0.155]
    size: [0.3, 0.12]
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
  position: [0.004598763070185977, 0.00533870935333732]
  yaw_deg: 0.19161784073690002

name: learn_slope
doc: >
  Learning the up-slope gait (paper Fig. 4B): 2 m of level floor ahead of the robot, then a
  12 degree slope of loose soil, 8 m long. Loose soil, because a rigid slope is not
  energy-hungry in this model: on rigid ground the tripod climbs 12 degrees for 3.69 A against
  3.53 A on level floor, within the error's dead zone (0.2 A), since the current is dominated
  by the stance legs holding the body and pressing against each other, not by the climb (the
  other gaits: 3.53-3.99 A, as on level floor). On soil the feet sink in under load (contact
  stiffness 1000 N/m: 1 cm under a foot carrying a third of the robot's weight) and grip a little
  less than on the lab floor (friction 0.72 against 0.8): a gait with few feet on the ground
  sinks deepest, and the tripod climbs for 0.54 A more than I_d, the other gaits for 0.34-0.37 A
  more, except the fast wave, which climbs at I_d (`cpgflow experiment learning`, currents.csv).
  Walls 2.4 m apart keep the robot on the slope.
terrain:
  x0: -1.0
  width: 4.0
  segments:
    - {kind: flat, length: 3.0}                  # x -1.0 .. 2.0: level floor
    - kind: slope                                # 2.0 .. 10.0: the slope of loose soil (+1.7 m)
      length: 8.0
      angle_deg: 12
      surface: {friction: 0.72, stiffness: 1000.0, damping: 50.0}
    - {kind: flat, length: 1.0}                  # the plateau
obstacles:                                       # the corridor's walls, 2 m high
  - {position: [5.5, 1.2], size: [13.0, 0.05, 2.4], z: -0.05}
  - {position: [5.5, -1.2], size: [13.0, 0.05, 2.4], z: -0.05}

name: scenario_slope_up
doc: >
  A 10 degree upward slope starting 0.3 m ahead of the robot, 2.5 m long (Table 1 "upward slope":
  fast wave gait, p = 8).
terrain:
  width: 3.0
  segments:
    - {kind: flat, length: 1.3}                  # x -1.0 .. 0.3: the robot starts at 0
    - {kind: slope, length: 2.5, angle_deg: 10}
    - {kind: flat, length: 1.0}

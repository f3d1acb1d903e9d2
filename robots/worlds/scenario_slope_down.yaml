name: scenario_slope_down
doc: >
  A 10 degree downward slope starting 0.3 m ahead of the robot (Table 1 "downward slope":
  transition or mixture gait, p = 6).
terrain:
  width: 3.0
  start_height: 0.5
  segments:
    - {kind: flat, length: 1.3}                  # x -1.0 .. 0.3: the robot starts at 0
    - {kind: slope, length: 2.5, angle_deg: -10}
    - {kind: flat, length: 1.0}

name: slope_down
doc: >
  A downward slope of 12 degrees from a raised start (Table 1 "downward slope": mixture gait, p = 6).
terrain:
  start_height: 0.32
  segments:
    - {kind: flat, length: 1.5}
    - {kind: slope, length: 1.5, angle_deg: -12}
    - {kind: flat, length: 1.5}

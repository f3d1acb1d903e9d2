name: slope_up
doc: >
  An upward slope of 12 degrees onto a plateau (Table 1 "upward slope": fast wave gait, p = 8).
terrain:
  segments:
    - {kind: flat, length: 1.5}      # x from -1.0 to 0.5: the robot starts here
    - {kind: slope, length: 1.5, angle_deg: 12}
    - {kind: flat, length: 1.5}

name: scenario_default
doc: >
  A gentle 4 degree incline in the dark: neither level floor (level until 2.9 degrees) nor a
  slope (a slope down to 5.2 degrees), nothing else to sense (Table 1 "default": slow wave gait, p = 9).
terrain:
  width: 3.0
  segments:
    - {kind: flat, length: 0.5}                  # x -1.0 .. -0.5
    - {kind: slope, length: 4.0, angle_deg: 4.0} # the robot starts on it, at 0

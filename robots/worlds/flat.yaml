name: flat
doc: >
  Level floor (Table 1 "level floor": tetrapod gait, p = 5).
floor: {friction: 0.8}

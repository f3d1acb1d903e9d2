name: scenario_level
doc: >
  Level floor, nothing else (Table 1 "level floor": tetrapod gait, p = 5). Also the floor of the
  upside-down scenario, which turns the robot over and back (experiments/scenarios.py).
floor: {friction: 0.8}

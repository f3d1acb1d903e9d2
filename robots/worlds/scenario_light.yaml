name: scenario_light
doc: >
  A normal lamp 1.5 m away, 35 degrees to the left of the robot's heading (Table 1 "light
  stimuli": tripod gait and orienting toward the light, p = 4).
lights:
  - {position: [1.2, 0.85, 0.2], strength: normal}

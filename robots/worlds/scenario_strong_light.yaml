name: scenario_strong_light
doc: >
  A strong lamp 2.5 m ahead: light at first, strong light from about 1.35 m on (Table 1 "strong
  light stimuli": resting, p = 1).
lights:
  - {position: [2.5, 0.0, 0.2], strength: strong}

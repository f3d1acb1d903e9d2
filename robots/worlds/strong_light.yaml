name: strong_light
doc: >
  A strong light source just ahead (Table 1 "strong light stimuli": resting, p = 1).
lights:
  - {position: [0.6, 0.0, 0.2], strength: strong}

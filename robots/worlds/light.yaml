name: light
doc: >
  A light source ahead, off the axis (Table 1 "light stimuli": tripod gait and phototaxis, p = 4).
lights:
  - {position: [2.0, 0.5, 0.2], strength: normal}

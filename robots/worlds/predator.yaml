name: predator
doc: >
  A predator attacks from behind after 3 s (Table 1 "attack of a predator": tripod escape, p = 4).
predators:
  - {time: 3.0, duration: 2.0, bearing_deg: 180, distance: 0.35}

name: scenario_predator
doc: >
  A predator attacks from behind at 12 s, heard and felt by the auditory-wind detector for 2 s
  (Table 1 "attack of a predator": tripod escape, p = 4).
predators:
  - {time: 12.0, duration: 2.0, bearing_deg: 180, amplitude: 1.0}

name: scenario_predator_ir7
doc: >
  Something appears 0.3 m behind the robot at 12 s for 3 s, seen by the rear infra-red sensor
  IR7 only: the auditory-wind detector stays silent (Table 1 "attack of a predator": tripod
  escape, p = 4).
predators:
  - {time: 12.0, duration: 3.0, bearing_deg: 180, amplitude: 0.0, distance: 0.3}

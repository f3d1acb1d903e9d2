name: parcours
doc: >
  The walking parcours of the paper's Fig. 3B, in its order, with a predator and a gentle incline
  added so that one run shows the behaviours of Table 1 in sequence (`cpgflow experiment
  parcours`): level floor (tetrapod) where a predator attacks from behind after 10 s (tripod
  escape), a gentle 4 degree incline (neither level nor a slope: the default slow wave), an upward
  slope (fast wave), rough ground with holes (fast wave; its holes are 8 cm wide: a foot over one
  rests on its rim or steps out again, and in six runs no leg was caught long enough for chaos,
  which the trap worlds test), a downward slope (transition gait), and a lamp on the level floor
  beyond (tripod toward the light, then resting in its strong light). Barriers line the corridor,
  1.3 m wide: the robot's heading drifts, and it turns away from them (orienting away from
  obstacles).
terrain:
  seed: 7
  width: 2.0
  segments:
    - {kind: flat, length: 2.5}                  # x -1.0 .. 1.5: level floor, the robot starts at 0
    - {kind: slope, length: 0.6, angle_deg: 4}   # 1.5 .. 2.1: gentle incline
    - {kind: flat, length: 0.1}
    - {kind: slope, length: 0.8, angle_deg: 10}  # 2.2 .. 3.0: upward slope (+0.18 m in all)
    - {kind: rough, length: 0.9, roughness: 0.012, holes: 5, hole_size: 0.08, hole_depth: 0.08}
    - {kind: slope, length: 1.0, angle_deg: -10} # 3.9 .. 4.9: downward slope, back to 0
    - {kind: flat, length: 2.5}                  # 4.9 .. 7.4: level floor with the lamp
obstacles:                                     # barriers along the corridor and across its start
  - {position: [3.2, 0.65], size: [8.4, 0.05, 0.6], z: -0.1}
  - {position: [3.2, -0.65], size: [8.4, 0.05, 0.6], z: -0.1}
  - {position: [-0.45, 0.0], size: [0.05, 1.35, 0.6], z: -0.1}
lights:
  - {position: [7.0, 0.0, 0.2], strength: normal}
predators:
  - {time: 10.0, duration: 2.0, bearing_deg: 180, distance: 0.3}

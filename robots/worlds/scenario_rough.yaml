name: scenario_rough
doc: >
  Rough ground with holes a foot drops into, from 0.4 m ahead of the robot, 3 m long (Table 1
  "rough terrain, hole areas": fast wave gait, p = 8).
terrain:
  seed: 3
  width: 3.0
  segments:
    - {kind: flat, length: 1.4}                  # x -1.0 .. 0.4
    - {kind: rough, length: 3.0, roughness: 0.015, holes: 14, hole_size: 0.08, hole_depth: 0.08}
    - {kind: flat, length: 1.0}

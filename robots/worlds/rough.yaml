name: rough
doc: >
  Rough ground with holes a leg can drop into (Table 1 "rough terrain, hole areas": fast wave
  gait, p = 8; "losing ground contact": chaos, self-untrapping).
terrain:
  seed: 3
  segments:
    - {kind: flat, length: 1.3}
    - {kind: rough, length: 3.0, roughness: 0.015, holes: 14, hole_size: 0.08, hole_depth: 0.08}
    - {kind: flat, length: 1.0}

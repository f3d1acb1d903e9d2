name: parcours
doc: >
  The walking parcours of the paper's Fig. 3B, in its order: level floor, upward slope, rough
  terrain with holes, downward slope, light source (phototaxis, then resting near the lamp),
  with barriers along the way and an obstacle on the level floor.
terrain:
  seed: 7
  width: 2.0
  segments:
    - {kind: flat, length: 2.5}                  # x -1.0 .. 1.5: level floor
    - {kind: slope, length: 1.5, angle_deg: 10}  # 1.5 .. 3.0: upward slope (+0.26 m)
    - {kind: rough, length: 2.5, roughness: 0.012, holes: 10, hole_size: 0.08, hole_depth: 0.08}
    - {kind: slope, length: 1.5, angle_deg: -10} # 5.5 .. 7.0: downward slope
    - {kind: flat, length: 3.0}                  # 7.0 .. 10.0: level floor with the light
obstacles:
  - {position: [0.9, 0.45], size: [0.15, 0.15, 0.2]}
  - {position: [4.5, 0.95], size: [11.0, 0.05, 0.6], z: -0.05}   # barriers
  - {position: [4.5, -0.95], size: [11.0, 0.05, 0.6], z: -0.05}
lights:
  - {position: [9.5, 0.0, 0.2], strength: normal}
predators: []

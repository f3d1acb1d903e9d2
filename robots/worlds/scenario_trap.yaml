name: scenario_trap
doc: >
  Stranded on a stone (Table 1 "losing ground contact": chaos, self-untrapping). The robot starts
  on top of a ridge across its path, 11 cm high, with a 14 cm top under its middle legs and 40
  degree flanks under its front and hind legs: the body rocks on the ridge and several feet stay
  off the ground for seconds. Chaos moves the legs until they find the flanks; the robot climbs
  down and walks on.
terrain:
  width: 3.0
  segments:
    - {kind: flat, length: 0.85}                 # x -1.0 .. -0.15
    - {kind: slope, length: 0.13, angle_deg: 40} # -0.15 .. -0.02: the rear flank (11 cm)
    - {kind: flat, length: 0.14}                 # -0.02 .. 0.12: the top, under the middle legs
    - {kind: slope, length: 0.13, angle_deg: -40}  # 0.12 .. 0.25: the front flank
    - {kind: flat, length: 4.0}
obstacles:                                       # walls along the corridor, where the terrain ends
  - {position: [1.5, 1.2], size: [5.0, 0.05, 0.3], z: -0.05}
  - {position: [1.5, -1.2], size: [5.0, 0.05, 0.3], z: -0.05}

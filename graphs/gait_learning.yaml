# Gait selection by the learning neuron (spec §8 [P]): v = Σ ω_k s_k picks p through a fixed
# monotone map, and ω grows with the product of sensor and motor-current error until v selects
# a gait that costs no more current than the tripod gait on flat ground.
name: gait_learning
doc: Filtered pitch, gyro and motor current -> the CPG's target period p, learned.

inputs:
  pitch: {unit: rad, doc: "filtered body pitch (preprocessing pitch)"}
  gyro: {unit: rad/s, doc: "tilt-rate envelope (preprocessing gyro)"}
  I: {unit: A, doc: "total motor current"}

outputs:
  p: learner.p
  v: learner.v
  e: error.e

blocks:
  s_IM:                          # the slope sensor s_s: 0 on level floor, 1 on a steep upslope
    type: SensorScale
    params: {in_range: [0.0, 0.2], out_range: [0.0, 1.0]}   # [D] 0 .. 0.2 rad (11.5°) nose up
    inputs: {x: inputs.pitch}
  s_GR:                          # the gyro sensor s_g: uncorrelated with the slope, stays near 0
    type: SensorScale
    params: {in_range: [0.0, 1.0], out_range: [0.0, 1.0]}   # [D] 0 .. 1 rad/s
    inputs: {x: inputs.gyro}
  error:
    type: CurrentError
    params:
      I_d: 2.0                   # [D] placeholder, A: measure the mean I of the tripod gait on flat ground
      window: 540                # [P] 20 s = 540 ticks of 0.037 s
      theta: 0.01                # [P] dead zone Θ of the error
    inputs: {I: inputs.I}
  learner:
    type: LearningNeuron
    params:
      sensors: [IM, GR]
      alpha: 0.001               # [D] learning rate per tick, α ≪ 1
      thresholds: [0.2, 0.4, 0.6, 0.8]   # [D] the fixed, arbitrary map v -> p [P]: below 0.2 p = 4,
      periods: [4, 5, 6, 8, 9]           # then 5, 6, 8, and 9 from v = 0.8 on
      w0: [0.0, 0.0]             # [D] untrained weights (weights_file: a stored map instead)
      learn: true
    inputs: {IM: s_IM.y, GR: s_GR.y, e: error.e}

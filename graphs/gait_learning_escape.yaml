# The second learning example of the paper (Fig. 4 text, Supplementary Figure 7): the same
# learning neuron (spec §8) learns to escape from a predator with a fast gait. Its error is not
# the motor current but pain: the predator close behind, seen by the rear infra-red sensor IR7.
# A gait that outruns the predator leaves the pain behind, the error falls to zero and the
# weight of the predator sensor stops growing; the fixed map v -> p starts from the default slow
# wave (Table 1 "default": p = 9) and steps through ever faster gaits.
name: gait_learning_escape
doc: Predator detector, gyro and rear proximity -> the CPG's target period p, learned.

inputs:
  predator: {doc: "predator detector (preprocessing predator): 1 during an attack and for seconds after"}
  gyro: {unit: rad/s, doc: "tilt-rate envelope (preprocessing gyro)"}
  IR7: {doc: "rear proximity, 0..1 (1 = touching)"}

outputs:
  p: learner.p
  v: learner.v
  e: error.e

blocks:
  s_GR:                          # the gyro sensor, as in gait_learning.yaml: uncorrelated here
    type: SensorScale
    params: {in_range: [0.1, 1.1]}   # [D]; onto [0, 1]: SensorScale's default out_range
    inputs: {x: inputs.gyro}
  pain:                          # something closer behind than 0.2 m hurts [D]: proximity 0.6
    type: SensorScale            # (0.2 m from the rear sensor) -> 0, touching -> 1 (out_range
    params: {in_range: [0.6, 1.0]}   # [0, 1]: SensorScale's default)
    inputs: {x: inputs.IR7}
  error:                         # the thresholded mean of the learning rule, of pain instead of
    type: CurrentError           # current: I_d = 0, no pain is the goal
    params:
      I_d: 0.0
      window: 135                # [D] 5 s: an attack lasts seconds, not the 20 s of the current
      # theta = 0.01, the dead zone Θ [P]: CurrentError's default (blocks/learning.py)
    inputs: {I: pain.y}
  learner:
    type: LearningNeuron
    params:
      sensors: [AW, GR]
      alpha: 0.0007              # [D] learning rate per tick: a full pain (0.68) moves v by 0.2 in 15 s
      # [D] the fixed map v -> p: below 0.2 the slow wave (the default gait), then ever faster
      # gaits, the tripod from 0.8 (thresholds = [0.2, 0.4, 0.6, 0.8]: LearningNeuron's default,
      # blocks/learning.py; the periods are this graph's own, the default runs fastest first)
      periods: [9, 8, 6, 5, 4]
      w0: [0.0, 0.0]             # [D] untrained weights
      # learn = true: LearningNeuron's default
    inputs: {AW: inputs.predator, GR: s_GR.y, e: error.e}

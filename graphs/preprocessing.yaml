# Sensor preprocessing for gait selection (spec §6 templates [G], values [D]): the raw sensor
# channels become the nine detector signals of Table 1 that the period selector reads, each
# 1.0 while its condition holds, 0.0 otherwise.
#
# Raw units assumed (the robot model delivers these):
#   FC1..FC6  foot contact of R1, R2, R3, L1, L2, L3, in [0, 1], 1 = foot on the ground
#   GR        gyro: tilt rate of the body, sqrt(roll rate² + pitch rate²), rad/s (yaw excluded,
#             so turning on the spot is not mistaken for rough ground)
#   IM        inclinometer: body pitch, rad, nose up +
#   LDR1/2    light, front left / right, normalised intensity in [0, 1]
#   IR7       rear infra-red, normalised proximity in [0, 1], 1 = touching
#   AW, UD    auditory-wind and upside-down detectors, 0 or 1
#
# Ticks are control ticks of 0.037 s (27 Hz); a low-pass neuron with self weight w has a time
# constant of 1/(1 − w) ticks.
name: preprocessing
doc: Raw sensors -> the nine detector signals of Table 1, plus filtered pitch and gyro signals.

inputs:
  FC1: {doc: "foot contact R1, 0..1 (1 = on the ground)"}
  FC2: {doc: "foot contact R2, 0..1"}
  FC3: {doc: "foot contact R3, 0..1"}
  FC4: {doc: "foot contact L1, 0..1"}
  FC5: {doc: "foot contact L2, 0..1"}
  FC6: {doc: "foot contact L3, 0..1"}
  GR: {unit: rad/s, doc: "gyro: body tilt rate"}
  IM: {unit: rad, doc: "inclinometer: body pitch (nose up +)"}
  LDR1: {doc: "light front left, 0..1"}
  LDR2: {doc: "light front right, 0..1"}
  IR7: {doc: "rear proximity, 0..1 (1 = touching)"}
  AW: {doc: "auditory-wind detector, 0 or 1"}
  UD: {doc: "upside-down detector, 0 or 1"}

outputs:
  upside_down: upside_down.y
  losing_contact: losing_contact.y
  predator: predator.y
  strong_light: strong_light.y
  light: light.y
  up_slope: up_slope.y
  down_slope: down_slope.y
  rough: rough.y
  level_floor: level_floor.y
  pitch: pitch.y          # filtered pitch, rad (the learning neuron's slope sensor)
  gyro: gyro.y            # tilt-rate envelope, rad/s (the learning neuron's gyro sensor)

blocks:
  # ---- foot contact [G]: s = 2x − 1, y(t+1) = tanh(5·s + 2·y(t)); y > 0 = on the ground
  # (in_range = [0, 1], the FC range: SensorScale's default; w_in = 5, w_self = 2, the
  # foot-contact template [G]: HysteresisNeuron's defaults, both in blocks/preprocessing.py)
  fc1_s: {type: SensorScale, params: {out_range: [-1, 1]}, inputs: {x: inputs.FC1}}
  fc2_s: {type: SensorScale, params: {out_range: [-1, 1]}, inputs: {x: inputs.FC2}}
  fc3_s: {type: SensorScale, params: {out_range: [-1, 1]}, inputs: {x: inputs.FC3}}
  fc4_s: {type: SensorScale, params: {out_range: [-1, 1]}, inputs: {x: inputs.FC4}}
  fc5_s: {type: SensorScale, params: {out_range: [-1, 1]}, inputs: {x: inputs.FC5}}
  fc6_s: {type: SensorScale, params: {out_range: [-1, 1]}, inputs: {x: inputs.FC6}}
  fc1: {type: HysteresisNeuron, inputs: {s: fc1_s.y}}
  fc2: {type: HysteresisNeuron, inputs: {s: fc2_s.y}}
  fc3: {type: HysteresisNeuron, inputs: {s: fc3_s.y}}
  fc4: {type: HysteresisNeuron, inputs: {s: fc4_s.y}}
  fc5: {type: HysteresisNeuron, inputs: {s: fc5_s.y}}
  fc6: {type: HysteresisNeuron, inputs: {s: fc6_s.y}}

  # feet off the ground: Σ (1 − y_k)/2 = 3 − ½·Σ y_k, from 0 (all down) to 6 (all off)
  three: {type: Constant, params: {value: 3.0}}
  feet_off:
    type: Sum
    params: {n: 7, weights: [-0.5, -0.5, -0.5, -0.5, -0.5, -0.5, 1.0]}
    inputs: {in0: fc1.y, in1: fc2.y, in2: fc3.y, in3: fc4.y, in4: fc5.y, in5: fc6.y, in6: three.y}

  # Feet off the ground over the last seconds: the one signal both FC detectors read. The
  # model's legs are stiff, so on uneven ground some stance legs hover a few mm up: on level floor
  # walking shows 1.5 (p = 5) to 1.9 (p = 4) feet off, on rough ground with holes 1.7-2.5 (up to
  # 3.15), at the foot of a 10° slope (the middle legs in the air) 2.1-3.1 for tens of seconds,
  # at its crest (the front and hind legs in the air) up to 3.35, stranded on a ridge 3.2-3.5
  # (forced-gait and closed-loop runs, `cpgflow scenario`)
  feet_off_slow:
    type: LowPassNeuron
    params: {w_self: 0.99}       # [D] 0.99: time constant 100 ticks = 3.7 s ("for long")
    inputs: {x: feet_off.y}

  # losing ground contact: more feet off for seconds than walking on rough ground or up a slope
  # shows. The crest of a 10° slope reaches the level too: a few seconds of chaos there, until the
  # legs find the ground again
  losing_contact:
    type: ThresholdDetector
    params:
      threshold: 3.2             # [D] 3.2 feet off on average for seconds: more than half of the legs
      release: 2.7               # [D] 2.7: contact is back; above the 2.6 that chaos itself shows on
                                 # rough ground, so the untrapping ends once the legs find ground
    inputs: {x: feet_off_slow.y}

  # ---- rough terrain, hole areas: more feet off than walking on level floor explains (a foot in
  # a hole during stance), or a shaking body. Wide hysteresis: the fast wave it selects lifts
  # fewer feet (0.85 on level floor) than the tetrapod, so rough ground must hold the detection
  # down to a level that only level floor goes below
  rough_fc:
    type: ThresholdDetector
    params:
      threshold: 2.3             # [D] 2.3 feet off (level floor: 1.5 at p = 5, 1.9 at p = 4; the
                                 # first strides after a change of period, gait and delay lines
                                 # still mixed: up to 2.15)
      release: 1.3               # [D] 1.3 (fast wave on rough ground: > 1.5; on level floor 0.85)
    inputs: {x: feet_off_slow.y}
  gyro:                          # the learning neuron's gyro sensor (an output)
    type: LowPassNeuron
    params:
      w_self: 0.95               # [D] 0.95: envelope of |GR| over 20 ticks = 0.7 s
      rectify: true
    inputs: {x: inputs.GR}
  shaking:                       # the rough-ground detector's: slower
    type: LowPassNeuron
    params:
      w_self: 0.98               # [D] 0.98: envelope of |GR| over 50 ticks = 1.9 s
      rectify: true
    inputs: {x: inputs.GR}
  rough_gr:
    type: ThresholdDetector
    params:
      threshold: 0.45            # [D] 0.45 rad/s mean tilt rate: the tetrapod stumbling over rough
                                 # ground reaches 0.55, walking on level floor 0.1, the lurch of the
                                 # first slow-wave strides after a change of period 0.38 (with the
                                 # 0.7 s envelope and 0.6 that lurch read as rough ground, and each
                                 # switch to p = 8 and back lurched again 7 s later)
      release: 0.3               # [D] 0.3 rad/s
    inputs: {x: shaking.y}
  rough:                         # [D] either sign of roughness (the selector reads > 0.5)
    type: Sum
    inputs: {in0: rough_fc.y, in1: rough_gr.y}

  # ---- slopes and level floor from the inclinometer
  pitch:                         # the learning neuron's slope sensor (an output)
    type: LowPassNeuron          # w_self = 0.9 [D]: 10 ticks = 0.37 s, smooths the pitching of a
                                 # stride: LowPassNeuron's default (blocks/preprocessing.py)
    inputs: {x: inputs.IM}
  incline:                       # the slope detectors': slower
    type: LowPassNeuron
    params: {w_self: 0.99}       # [D] 0.99: 100 ticks = 3.7 s. It rides out a foot dropping into a
    inputs: {x: inputs.IM}       # hole and the lurch of the first slow-wave stride after a change of
                                 # period (0.2 rad for 0.4 s), which with 0.9 or 0.97 switched a
                                 # 4° incline to "upward slope" after every switch to p = 9
  up_slope:
    type: ThresholdDetector
    params:
      threshold: 0.12            # [D] 0.12 rad = 6.9° nose up
      release: 0.09              # [D] 0.09 rad = 5.2°
    inputs: {x: incline.y}
  down_slope:
    type: ThresholdDetector
    params:
      direction: below
      threshold: -0.12           # [D] −0.12 rad = 6.9° nose down
      release: -0.09             # [D] −0.09 rad
    inputs: {x: incline.y}
  tilt:
    type: LowPassNeuron
    params:
      w_self: 0.99               # [D] 0.99: envelope of |pitch| over 100 ticks, as incline
      rectify: true
    inputs: {x: inputs.IM}
  # level floor: IM ≈ 0. "All FC normal" is the priority's part: rough terrain and losing
  # ground contact, both read from FC, rank above level floor. Between the level tolerance
  # (released above 2.9°) and the slope thresholds (released below 5.2°) nothing specific is
  # sensed: the default gait (p = 9), e.g. on a 4° incline, whose pitch the slow wave keeps
  # within ±0.01 rad once a stride has passed (the hysteresis bands never meet)
  level_floor:
    type: ThresholdDetector
    params:
      direction: below
      threshold: 0.04            # [D] 0.04 rad = 2.3° mean |pitch| (level floor walking: < 0.01)
      release: 0.05              # [D] 0.05 rad = 2.9°
    inputs: {x: tilt.y}

  # ---- light: per side, so a lamp seen by one LDR counts. The sensor interface maps 0-500 lx
  # onto 0..1; a "normal" lamp (100 cd) straight ahead gives 73/d² lx (d in m; the LDRs look 30°
  # to the sides), a "strong" one (1000 cd) ten times that
  light_L:
    type: ThresholdDetector
    params: {threshold: 0.06, release: 0.04}  # [D] light: 30 lx (a normal lamp 1.6 m ahead),
    inputs: {x: inputs.LDR1}                  # released at 20 lx (1.9 m)
  light_R:
    type: ThresholdDetector
    params: {threshold: 0.06, release: 0.04}  # [D] as light_L
    inputs: {x: inputs.LDR2}
  light:
    type: Sum
    inputs: {in0: light_L.y, in1: light_R.y}
  strong_L:
    type: ThresholdDetector
    params: {threshold: 0.8, release: 0.6}    # [D] strong light: 400 lx (a normal lamp 0.43 m
    inputs: {x: inputs.LDR1}                  # ahead, a strong one 1.35 m), released at 300 lx
  strong_R:
    type: ThresholdDetector
    params: {threshold: 0.8, release: 0.6}    # [D] as strong_L
    inputs: {x: inputs.LDR2}
  strong_light:
    type: Sum
    inputs: {in0: strong_L.y, in1: strong_R.y}

  # ---- attack of a predator: the auditory-wind detector, or something close behind
  aw:
    type: ThresholdDetector      # threshold = 0.5 [D], as AW is 0/1: ThresholdDetector's default
                                 # (blocks/preprocessing.py)
    inputs: {x: inputs.AW}
  behind:
    type: ThresholdDetector
    params: {release: 0.4}       # [D] released at IR7 proximity 0.4 (0.3 m behind the rear sensor);
                                 # on at threshold = 0.5 (0.25 m) [D]: ThresholdDetector's default
                                 # (blocks/preprocessing.py)
    inputs: {x: inputs.IR7}
  threat:
    type: Sum
    inputs: {in0: aw.y, in1: behind.y}
  # the escape outlasts the stimulus: a low-pass trace of the threat, detected down to 0.05
  escape:
    type: LowPassNeuron
    params: {w_self: 0.99}       # [D] 0.99: a 2 s attack is escaped from for 8 s more: the
                                 # tripod needs the delay lines' 4.7 s to take over all six legs
    inputs: {x: threat.y}
  predator:
    type: ThresholdDetector
    params: {threshold: 0.05}    # [D] 0.05: on 6 ticks (0.2 s) after the stimulus
    inputs: {x: escape.y}

  # ---- turned upside-down
  upside_down:
    type: ThresholdDetector      # threshold = 0.5 [D], as UD is 0/1: ThresholdDetector's default
                                 # (blocks/preprocessing.py)
    inputs: {x: inputs.UD}

# the detector flags, for recordings (the scenarios read the behaviour from them)
probes: [upside_down.y, losing_contact.y, predator.y, strong_light.y, light.y, up_slope.y,
         down_slope.y, rough.y, level_floor.y, feet_off_slow.y]

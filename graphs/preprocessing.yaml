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
  fc1_s: {type: SensorScale, params: {in_range: [0, 1], out_range: [-1, 1]}, inputs: {x: inputs.FC1}}
  fc2_s: {type: SensorScale, params: {in_range: [0, 1], out_range: [-1, 1]}, inputs: {x: inputs.FC2}}
  fc3_s: {type: SensorScale, params: {in_range: [0, 1], out_range: [-1, 1]}, inputs: {x: inputs.FC3}}
  fc4_s: {type: SensorScale, params: {in_range: [0, 1], out_range: [-1, 1]}, inputs: {x: inputs.FC4}}
  fc5_s: {type: SensorScale, params: {in_range: [0, 1], out_range: [-1, 1]}, inputs: {x: inputs.FC5}}
  fc6_s: {type: SensorScale, params: {in_range: [0, 1], out_range: [-1, 1]}, inputs: {x: inputs.FC6}}
  fc1: {type: HysteresisNeuron, params: {w_in: 5.0, w_self: 2.0}, inputs: {s: fc1_s.y}}
  fc2: {type: HysteresisNeuron, params: {w_in: 5.0, w_self: 2.0}, inputs: {s: fc2_s.y}}
  fc3: {type: HysteresisNeuron, params: {w_in: 5.0, w_self: 2.0}, inputs: {s: fc3_s.y}}
  fc4: {type: HysteresisNeuron, params: {w_in: 5.0, w_self: 2.0}, inputs: {s: fc4_s.y}}
  fc5: {type: HysteresisNeuron, params: {w_in: 5.0, w_self: 2.0}, inputs: {s: fc5_s.y}}
  fc6: {type: HysteresisNeuron, params: {w_in: 5.0, w_self: 2.0}, inputs: {s: fc6_s.y}}

  # feet off the ground: Σ (1 − y_k)/2 = 3 − ½·Σ y_k, from 0 (all down) to 6 (all off)
  three: {type: Constant, params: {value: 3.0}}
  feet_off:
    type: Sum
    params: {n: 7, weights: [-0.5, -0.5, -0.5, -0.5, -0.5, -0.5, 1.0]}
    inputs: {in0: fc1.y, in1: fc2.y, in2: fc3.y, in3: fc4.y, in4: fc5.y, in5: fc6.y, in6: three.y}

  # losing ground contact: several feet off for long. Walking lifts 6/p feet on average
  # (1.5 in the tripod gait), so "several" is more than half of the legs, "long" seconds.
  feet_off_slow:
    type: LowPassNeuron
    params: {w_self: 0.99}       # [D] 0.99: time constant 100 ticks = 3.7 s ("for long")
    inputs: {x: feet_off.y}
  losing_contact:
    type: ThresholdDetector
    params:
      threshold: 3.0             # [D] 3.0 feet off on average: more than half of the legs
      release: 2.0               # [D] 2.0: contact is back when two or fewer are off
    inputs: {x: feet_off_slow.y}

  # ---- rough terrain, hole areas: more feet off than walking explains (a foot in a hole
  # during stance), or a shaking body
  feet_off_fast:
    type: LowPassNeuron
    params: {w_self: 0.96}       # [D] 0.96: time constant 25 ticks = 0.9 s, about one stride
    inputs: {x: feet_off.y}
  rough_fc:
    type: ThresholdDetector
    params:
      threshold: 2.5             # [D] 2.5 feet off on average (tripod walking: 1.5)
      release: 2.0               # [D] 2.0
    inputs: {x: feet_off_fast.y}
  gyro:
    type: LowPassNeuron
    params:
      w_self: 0.95               # [D] 0.95: envelope of |GR| over 20 ticks = 0.7 s
      rectify: true
    inputs: {x: inputs.GR}
  rough_gr:
    type: ThresholdDetector
    params:
      threshold: 0.6             # [D] 0.6 rad/s mean tilt rate (to be checked against level walking)
      release: 0.4               # [D] 0.4 rad/s
    inputs: {x: gyro.y}
  rough:                         # [D] either sign of roughness (the selector reads > 0.5)
    type: Sum
    inputs: {in0: rough_fc.y, in1: rough_gr.y}

  # ---- slopes and level floor from the inclinometer
  pitch:
    type: LowPassNeuron
    params: {w_self: 0.9}        # [D] 0.9: 10 ticks = 0.37 s, smooths the pitching of a stride
    inputs: {x: inputs.IM}
  up_slope:
    type: ThresholdDetector
    params:
      threshold: 0.10            # [D] 0.10 rad = 5.7° nose up
      release: 0.07              # [D] 0.07 rad = 4.0°
    inputs: {x: pitch.y}
  down_slope:
    type: ThresholdDetector
    params:
      direction: below
      threshold: -0.10           # [D] −0.10 rad = 5.7° nose down
      release: -0.07             # [D] −0.07 rad
    inputs: {x: pitch.y}
  tilt:
    type: LowPassNeuron
    params:
      w_self: 0.9                # [D] 0.9: envelope of |pitch| over 10 ticks
      rectify: true
    inputs: {x: inputs.IM}
  # level floor: IM ≈ 0. "All FC normal" is the priority's part: rough terrain and losing
  # ground contact, both read from FC, rank above level floor. Between the level tolerance
  # and the slope thresholds nothing specific is sensed: the default gait (p = 9).
  level_floor:
    type: ThresholdDetector
    params:
      direction: below
      threshold: 0.05            # [D] 0.05 rad = 2.9° mean |pitch|
      release: 0.06              # [D] 0.06 rad = 3.4°
    inputs: {x: tilt.y}

  # ---- light: per side, so a lamp seen by one LDR counts
  light_L:
    type: ThresholdDetector
    params: {threshold: 0.3, release: 0.25}   # [D] light: intensity 0.3, released at 0.25
    inputs: {x: inputs.LDR1}
  light_R:
    type: ThresholdDetector
    params: {threshold: 0.3, release: 0.25}   # [D] as light_L
    inputs: {x: inputs.LDR2}
  light:
    type: Sum
    inputs: {in0: light_L.y, in1: light_R.y}
  strong_L:
    type: ThresholdDetector
    params: {threshold: 0.8, release: 0.7}    # [D] strong light: intensity 0.8, released at 0.7
    inputs: {x: inputs.LDR1}
  strong_R:
    type: ThresholdDetector
    params: {threshold: 0.8, release: 0.7}    # [D] as strong_L
    inputs: {x: inputs.LDR2}
  strong_light:
    type: Sum
    inputs: {in0: strong_L.y, in1: strong_R.y}

  # ---- attack of a predator: the auditory-wind detector, or something close behind
  aw:
    type: ThresholdDetector
    params: {threshold: 0.5}                  # [D] 0.5: AW is 0/1
    inputs: {x: inputs.AW}
  behind:
    type: ThresholdDetector
    params: {threshold: 0.5, release: 0.4}    # [D] IR7 proximity 0.5, released at 0.4
    inputs: {x: inputs.IR7}
  threat:
    type: Sum
    inputs: {in0: aw.y, in1: behind.y}
  # the escape outlasts the stimulus: a low-pass trace of the threat, detected down to 0.05
  escape:
    type: LowPassNeuron
    params: {w_self: 0.97}       # [D] 0.97: a 2 s attack is escaped from for 3.5 s more
    inputs: {x: threat.y}
  predator:
    type: ThresholdDetector
    params: {threshold: 0.05}    # [D] 0.05: on within 2 ticks of the stimulus
    inputs: {x: escape.y}

  # ---- turned upside-down
  upside_down:
    type: ThresholdDetector
    params: {threshold: 0.5}     # [D] 0.5: UD is 0/1
    inputs: {x: inputs.UD}

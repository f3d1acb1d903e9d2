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
#   m         the controller's own 18 motor commands of the previous tick: which legs it tells
#             to stand (their CTr command held down by the swing gate)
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
  m: {shape: [18], default: -1.0, doc: "the controller's motor commands of the previous tick, legs R1..L3 x TC, CTr, FTi (default: every leg down)"}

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
  ir_ahead: ir_ahead.y    # 1 while the front IRs look ahead, 0 while the nose dips at the ground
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

  # ---- does a leg told to stand find the ground? Per leg, the share of its settled stance (its
  # CTr command held down by the swing gate for more than grace = 10 ticks [D], 0.37 s, the time
  # a foot needs to come down) in which its foot touches nothing, over 3.7 s (w_self = 0.99 [D]);
  # a leg counts once it has stood 30 % of the window (s_min = 0.3 [D]), so the legs the delay
  # lines hold still for the first 4.7 s are not compared with walking ones; uneven leaves out a
  # body rocking on a diagonal, up to 0.4 of the stance (rocking = true, rock = 0.4 [D]), and
  # single a leg a crest explains (crest = 0.04 rad [D]). All StanceContact's defaults
  # (blocks/preprocessing.py). Measured in the parcours (3 seeds): level floor walking 0-0.1 per
  # leg; a foot hanging in a hole 0.9-1.0; a change of grade under the stiff body lifts legs in
  # pairs: both middle legs at the foot of a slope (0.7-0.96 each, for tens of seconds), the
  # front and hind pairs at a crest (0.4-0.9). A crest also lifts one leg alone, a front leg
  # while the body climbs or a hind leg while it descends: grade, the incline's slow pitch, tells
  # single which of those to leave to the grade
  stance:
    type: StanceContact
    inputs: {m: inputs.m, R1: fc1.y, R2: fc2.y, R3: fc3.y, L1: fc4.y, L2: fc5.y, L3: fc6.y, grade: incline.y}

  # losing ground contact: one leg finds no ground where the other five do (single: the largest
  # share minus the second largest, 0 while a crest explains the leg). Outside holes the parcours
  # reads at most 0.3-0.66 (95th percentile per segment; grade changes lift pairs, which read
  # alike), a foot hanging in the trap's pit reaches 0.6 within 4-8 s
  losing_contact:
    type: ThresholdDetector
    params:
      threshold: 0.6             # [D] 0.6: with 0.5 the parcours' crests gave 2-3 false episodes a run
      release: 0.3               # [D] 0.3: the leg stands again
    inputs: {x: stance.single}

  # ---- rough terrain, hole areas: left and right legs finding the ground differently in a way
  # a rocking body does not explain (uneven: bumps and holes differ from side to side at random),
  # while the body lies level, or a shaking body. Medians over a segment (6 parcours runs):
  # level floor 0.05-0.07, rough ground 0.34-0.74, the foot of the 10° slope 0.17-0.41 (but
  # pitched 4-10°: not level), the foot of the down slope 0.11-0.35, the foot of the 4° incline
  # 0.07-0.12 (never above 0.4: the compliant backbone, robots/model.py, lets the front segment
  # follow the grade; with a stiff one the middle legs hung there, 0.25-0.35, and read as rough)
  # The threshold sees uneven contact only while the body lies level (uneven_level, below): with
  # the level gate after it, a reading latched on the down slope (0.5-1.0 while the body pitched
  # 5-9°) counted the moment the body leveled at its foot, its windows still holding the slope's
  # hanging legs: fast wave for 5-6 s at x 5.03 in parcours seeds 1 and 5
  uneven_contact:
    type: ThresholdDetector
    params:
      threshold: 0.4             # [D] 0.4: with 0.5 the rough scenario held p = 8 only 75-91 % of
      release: 0.2               # its time on rough ground; 0.2 [D]
    inputs: {x: uneven_level.y}
  level_body:
    type: ThresholdDetector
    params:
      direction: below
      threshold: 0.03            # [D] 0.03 rad = 1.7° mean |pitch| (tilt, 3.7 s), released above
      release: 0.04              # 0.04 rad = 2.3°: rough ground lies within 0.035; coming off the
                                 # down slope the stance windows still hold the slope's hanging
                                 # legs, which with 0.05/0.06 read as rough at its foot in 5 of 6
                                 # parcours runs (3 s after leveling, uneven 0.5-0.7), with these
                                 # in 2, and with the gate before the threshold (uneven_level) in 1
                                 # (the rough scenario: p = 8 for all of its rough time)
    inputs: {x: tilt.y}
  uneven_level:                  # uneven contact on a level body
    type: Product
    inputs: {in0: stance.uneven, in1: level_body.y}
  rough_trace:                   # rough ground is rough between its bumps: held for seconds
    type: LowPassNeuron
    params: {w_self: 0.99}       # [D] 0.99: 100 ticks; with the 0.05 below, held 11 s after the
    inputs: {x: uneven_contact.y}  # last uneven step. Rough ground dips below the release for
                                 # 2-5 s, and where both middle legs hang alike in one dip (0.6-0.9
                                 # each, uneven 0-0.2) for 8 s: with 0.98 (5.5 s) that read as
                                 # level floor (parcours seed 0, x 3.61: the tetrapod for 7 s)
  rough_fc:
    type: ThresholdDetector
    params: {threshold: 0.05}    # [D] 0.05: on 6 ticks after uneven contact on level pitch
    inputs: {x: rough_trace.y}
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
      release: 0.04              # [D] 0.04 rad = 2.3°: held down to where level floor begins, so
                                 # leaving a slope (its foot, its crest) is never 'nothing specific'
    inputs: {x: incline.y}
  down_slope:
    type: ThresholdDetector
    params:
      direction: below
      threshold: -0.09           # [D] −0.09 rad = 5.2° nose down, sooner than up_slope: a body
                                 # coming over the crest of a downward slope straddles it on its
                                 # middle legs, tipped by half the grade (parcours, 10° slope: 4
                                 # of 6 runs held −0.09 to −0.10 for 3-11 s with −0.12, in the
                                 # default gait); a leg in the trap's pit tips it past −0.09 for
                                 # under a second, while rough ground (ranked higher) is read
      release: -0.04             # [D] −0.04 rad, as up_slope
    inputs: {x: incline.y}
  tilt:
    type: LowPassNeuron
    params:
      w_self: 0.99               # [D] 0.99: envelope of |pitch| over 100 ticks, as incline
      rectify: true
    inputs: {x: inputs.IM}
  # level floor: IM ≈ 0. "All FC normal" is the priority's part: rough terrain and losing
  # ground contact, both read from FC, rank above level floor. Between the level tolerance
  # (released above 2.9°) and the slope thresholds (6.9° up, 5.2° down) nothing specific is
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
  # to the sides), a "strong" one (1000 cd) ten times that. Each LDR is smoothed first: a
  # threshold on the raw reading fires on its noise (the closed loop's 1 lx std), a lamp's 27 lx
  # crossing 30 lx within seconds (parcours: 0.1 m before the lamp is in reach); over 0.37 s the
  # noise is 0.23 lx
  ldr_L:
    type: LowPassNeuron          # w_self = 0.9 [D]: 10 ticks = 0.37 s, LowPassNeuron's default
    inputs: {x: inputs.LDR1}
  ldr_R:
    type: LowPassNeuron          # [D] as ldr_L
    inputs: {x: inputs.LDR2}
  light_L:
    type: ThresholdDetector
    params: {threshold: 0.06, release: 0.04}  # [D] light: 30 lx (a normal lamp 1.6 m ahead),
    inputs: {x: ldr_L.y}                      # released at 20 lx (1.9 m)
  light_R:
    type: ThresholdDetector
    params: {threshold: 0.06, release: 0.04}  # [D] as light_L
    inputs: {x: ldr_R.y}
  light:
    type: Sum
    inputs: {in0: light_L.y, in1: light_R.y}
  strong_L:
    type: ThresholdDetector
    params: {threshold: 0.8, release: 0.6}    # [D] strong light: 400 lx (a normal lamp 0.43 m
    inputs: {x: ldr_L.y}                      # ahead, a strong one 1.35 m), released at 300 lx
  strong_R:
    type: ThresholdDetector
    params: {threshold: 0.8, release: 0.6}    # [D] as strong_L
    inputs: {x: ldr_R.y}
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
  # the rear IR looks back and level: with the nose up more than the slope explains (the body
  # rearing on rough ground, 17° in the parcours) it looks down at the floor, 0.3 m behind
  rearing:
    type: Sum
    params: {weights: [1.0, -1.0]}
    inputs: {in0: pitch.y, in1: incline.y}   # pitch over 0.37 s less pitch over 3.7 s, rad
  rear_level:
    type: ThresholdDetector
    params:
      direction: below
      threshold: 0.08            # [D] 0.08 rad = 4.6° above the slope's pitch (a stride pitches the
      release: 0.1               # body by ±1°); released at 0.1 rad = 5.7°
      initial: true
    inputs: {x: rearing.y}
  behind_level:
    type: Product
    inputs: {in0: behind.y, in1: rear_level.y}
  # the front IRs (orienting.yaml) look ahead and level: with the nose down more than the slope
  # explains, or steeper than any slope of the parcours (the body fallen nose-first into a hole of
  # rough ground, 20-27°), they see the ground ahead as an obstacle
  front_level:
    type: ThresholdDetector
    params:
      threshold: -0.08           # [D] as rear_level, nose down: trusted again above −0.08 rad,
      release: -0.1              # no more below −0.1 rad (5.7°) under the slope's pitch
      initial: true
    inputs: {x: rearing.y}
  not_diving:
    type: ThresholdDetector
    params:
      threshold: -0.24           # [D] −0.26 rad = 15° nose down, steeper than the 10° down slope is
      release: -0.26             # walked (pitch −0.16 to −0.2, for 0.2 s −0.275 at its crest); a
      initial: true              # front foot in a hole of rough ground: −0.35 to −0.5 for tens of
                                 # seconds (parcours, seed 0). Trusted again above −0.24 rad
    inputs: {x: pitch.y}
  ir_ahead:
    type: Product
    inputs: {in0: front_level.y, in1: not_diving.y}
  threat:
    type: Sum
    inputs: {in0: aw.y, in1: behind_level.y}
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
         down_slope.y, rough.y, level_floor.y]

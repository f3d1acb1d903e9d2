# The AMOS-WD06 neural controller of Steingrube et al., Nature Physics 6 (2010): the robot's
# 20 sensor channels in, its 19 joint targets out (spec §0). Every module is a subgraph file
# next to this one; [P], [G], [D] mark where a value comes from (see the spec), and every
# [D] value sits in these files with its default.
#
#   sensors ─► pre ─► gait ──p──► cpg ─► post ─► motor ─► reflex ─► joints ─► q, BJ
#               │      └── p ─────────────▲        ▲        ▲
#               └── upside_down ───────────────────│────────┘
#   IR1..IR4, LDR1, LDR2 ─► orient ─ u_L, u_R ─────┘
#
# Sensor units assumed (the robot model delivers these; the defaults are a robot standing on
# level floor in the dark, so `cpgflow run amos_wd06.yaml` needs no input file):
#   FC1..FC6  foot contact of R1, R2, R3, L1, L2, L3, in [0, 1], 1 = foot on the ground
#   LDR1/2    light, front left / right: normalised intensity in [0, 1]
#   IR1..IR7  infra-red: normalised proximity in [0, 1], 1 = touching (IR5, IR6 switched off)
#   GR        gyro: body tilt rate sqrt(roll rate² + pitch rate²), rad/s
#   IM        inclinometer: body pitch, rad, nose up +
#   I         total motor current, A (read by the learning variant, amos_wd06_learning.yaml)
#   AW, UD    auditory-wind and upside-down detectors, 0 or 1
#
# Outputs: q, the 18 leg joint targets in rad, legs R1, R2, R3, L1, L2, L3 × TC, CTr, FTi
# (the robot's R1_TC, R1_CTr, ..., L3_FTi), and BJ, the backbone joint target (held).
#
# Open-loop gaits: cpgflow run amos_wd06.yaml --set gait.selector.force=5 --record out.npz
name: amos_wd06
doc: AMOS-WD06 controller, sensors -> joint targets (Steingrube et al. 2010).
dt: 0.037                        # [G] s per control tick (27 Hz)

inputs:  # FC1..UD: preprocessing; IR1..IR4, LDR1, LDR2: orienting; I: learning; IR5, IR6 unused
  FC1: {default: 1.0, doc: "foot contact R1: 0..1, 1 = on the ground"}
  FC2: {default: 1.0, doc: "foot contact R2: 0..1"}
  FC3: {default: 1.0, doc: "foot contact R3: 0..1"}
  FC4: {default: 1.0, doc: "foot contact L1: 0..1"}
  FC5: {default: 1.0, doc: "foot contact L2: 0..1"}
  FC6: {default: 1.0, doc: "foot contact L3: 0..1"}
  GR: {default: 0.0, unit: rad/s, doc: "gyro: body tilt rate"}
  IM: {default: 0.0, unit: rad, doc: "inclinometer: body pitch, nose up +"}
  LDR1: {default: 0.0, doc: "light, front left: intensity 0..1"}
  LDR2: {default: 0.0, doc: "light, front right: intensity 0..1"}
  IR7: {default: 0.0, doc: "infra-red rear: proximity 0..1, 1 = touching"}
  AW: {default: 0.0, doc: "auditory-wind detector: 0 or 1"}
  UD: {default: 0.0, doc: "upside-down detector: 0 or 1"}
  IR1: {default: 0.0, doc: "infra-red front left: proximity 0..1"}
  IR2: {default: 0.0, doc: "infra-red front right: proximity 0..1"}
  IR3: {default: 0.0, doc: "infra-red at the left front leg: proximity 0..1"}
  IR4: {default: 0.0, doc: "infra-red at the right front leg: proximity 0..1"}
  IR5: {default: 0.0, doc: "infra-red left middle leg: switched off, unused"}
  IR6: {default: 0.0, doc: "infra-red right middle leg: switched off, unused"}
  I: {default: 0.0, unit: A, doc: "total motor current (unused by the fixed selector)"}

outputs:
  q: joints.q
  BJ: joints.backbone

blocks:
  pre:
    graph: preprocessing.yaml
    inputs: {FC1: inputs.FC1, FC2: inputs.FC2, FC3: inputs.FC3, FC4: inputs.FC4, FC5: inputs.FC5,
             FC6: inputs.FC6, GR: inputs.GR, IM: inputs.IM, LDR1: inputs.LDR1, LDR2: inputs.LDR2,
             IR7: inputs.IR7, AW: inputs.AW, UD: inputs.UD}
  gait:
    graph: gait_selection.yaml
    inputs: {upside_down: pre.upside_down, losing_contact: pre.losing_contact, predator: pre.predator,
             strong_light: pre.strong_light, light: pre.light, up_slope: pre.up_slope,
             down_slope: pre.down_slope, rough: pre.rough, level_floor: pre.level_floor}
  cpg:
    graph: cpg.yaml
    inputs: {p: gait.p}
  post:
    graph: postprocessing.yaml
    inputs: {x1: cpg.x1, x2: cpg.x2, p: gait.p}
  orient:
    graph: orienting.yaml
    inputs: {IR1: inputs.IR1, IR2: inputs.IR2, IR3: inputs.IR3, IR4: inputs.IR4,
             LDR1: inputs.LDR1, LDR2: inputs.LDR2}
  motor:
    graph: motor_control.yaml
    inputs: {c_A: post.post1, c_B: post.post2, u_L: orient.u_L, u_R: orient.u_R}
  reflex:
    graph: reflex.yaml
    inputs: {m: motor.m, UD: pre.upside_down}
  joints:
    type: JointMapping           # the robot model decides the final windows [D]
    params:
      tc_front: [0.0, 50.0]      # [G] AMOS II window, deg, for commands −1 .. +1
      tc_middle: [-30.0, 20.0]   # [G]
      tc_hind: [-60.0, -10.0]    # [G]
      ctr: [45.0, 75.0]          # [G]
      fti: [-130.0, -120.0]      # [G]
      backbone: 0.0              # [G] the backbone joint is held still
    inputs: {m: reflex.m}

probes: [gait.p, cpg.mu, cpg.x1, cpg.x2, post.post1, post.post2, motor.psn.n10, motor.psn.n11,
         orient.u_L, orient.u_R, reflex.m, joints.q, joints.backbone]

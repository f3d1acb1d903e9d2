# The AMOS-WD06 neural controller of Steingrube et al., Nature Physics 6 (2010): the robot's
# 20 sensor channels in, its 18 motor commands out (spec §0). Every module is a subgraph file
# next to this one; [P], [G], [D] mark where a value comes from (see the spec), and every
# [D] value sits in these files with its default.
#
#   sensors ─► pre ─► gait ──p──► cpg ─► post ─► motor ─► reflex ─► m
#               │      └── p ─────────────▲        ▲        ▲
#               └── upside_down ───────────────────│────────┘
#   IR1..IR4, LDR1, LDR2 ─► orient ─ u_L, u_R ─────┘
#   m ─► m_last (one tick later) ─► pre: the legs the controller tells to stand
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
# Output: m, the 18 motor commands in [−1, 1], legs R1, R2, R3, L1, L2, L3 × TC, CTr, FTi
# (cpgflow.blocks.motor.JOINT_NAMES). The robot maps them onto its joint windows, in radians:
# actuator_interface.yaml for AMOS-WD06, as sensor_interface.yaml maps its sensors.
#
# Open-loop gaits: cpgflow run amos_wd06.yaml --set gait.selector.force=5 --record out.npz
name: amos_wd06
doc: AMOS-WD06 controller, sensors -> motor commands (Steingrube et al. 2010).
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
  m: reflex.m                    # motor commands in [−1, 1], legs R1..L3 × TC, CTr, FTi

blocks:
  pre:
    graph: preprocessing.yaml
    inputs: {"*": inputs, m: m_last.y}   # every sensor it reads, by name; its own commands
  gait:
    graph: gait_selection.yaml
    inputs: {"*": pre}           # the nine Table 1 conditions, by name
  cpg:
    graph: cpg.yaml
    inputs: {p: gait.p}
  post:
    graph: postprocessing.yaml
    inputs: {x1: cpg.x1, x2: cpg.x2, p: gait.p}
  orient:
    graph: orienting.yaml
    inputs: {"*": inputs, ahead: pre.ir_ahead}   # IR1..IR4, LDR1, LDR2 by name; ahead: not at the ground
  motor:
    graph: motor_control.yaml
    inputs: {c_A: post.post1, c_B: post.post2, u_L: orient.u_L, u_R: orient.u_R}
  reflex:
    graph: reflex.yaml
    inputs: {m: motor.m, UD: pre.upside_down}
  m_last:                        # the commands of the previous tick: whether a leg told to stand
    type: UnitDelay              # finds the ground (pre.stance) closes the loop through the CPG
    params: {shape: [18], initial: -1.0}   # [D] -1: at the start every leg is told to stand
    inputs: {u: reflex.m}

probes: [gait.p, cpg.mu, cpg.x1, cpg.x2, post.post1, post.post2, motor.psn.n10, motor.psn.n11,
         orient.u_L, orient.u_R, reflex.m]

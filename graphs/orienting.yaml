# Orienting (spec §0, §4, §6): the front infra-red and light sensors steer the two VRNs,
# away from obstacles and toward light. Each sensor pair goes through a minimal recurrent
# controller [G]: self weight > 1 holds a detection, cross inhibition picks one side.
#
# Raw units assumed: IR1..IR4 normalised proximity in [0, 1] (1 = touching), LDR1, LDR2
# normalised light intensity in [0, 1] (0..500 lx); both are scaled onto [−1, 1] (−1 = nothing
# sensed). From rest (the other side off, so its cross connection excites), an IR controller
# switches on above a scaled input of −0.57: a proximity of 0.22, 0.39 m with the sensor
# interface's 0.5 m range.
name: orienting
doc: IR1..IR4 and LDR1, LDR2 -> the steering inputs u_L, u_R of the VRNs.

inputs:
  IR1: {doc: "proximity front left, 0..1"}
  IR2: {doc: "proximity front right, 0..1"}
  IR3: {doc: "proximity at the left front leg, 0..1"}
  IR4: {doc: "proximity at the right front leg, 0..1"}
  LDR1: {doc: "light front left, 0..1"}
  LDR2: {doc: "light front right, 0..1"}
  ahead: {default: 1.0, doc: "1 while the front IRs look ahead, 0 while the body's nose dips at the ground (preprocessing.yaml ir_ahead)"}

outputs:
  u_L: orient.u_L
  u_R: orient.u_R

blocks:
  # [D] every raw IR reading (in_range: SensorScale's default, 0..1) onto −1..1: 0 = nothing sensed -> −1
  # a front IR that looks at the ground reads nothing (0): the ground is no obstacle
  ir1_g: {type: Product, inputs: {in0: inputs.IR1, in1: inputs.ahead}}
  ir2_g: {type: Product, inputs: {in0: inputs.IR2, in1: inputs.ahead}}
  ir3_g: {type: Product, inputs: {in0: inputs.IR3, in1: inputs.ahead}}
  ir4_g: {type: Product, inputs: {in0: inputs.IR4, in1: inputs.ahead}}
  ir1_s: {type: SensorScale, params: {out_range: [-1, 1]}, inputs: {x: ir1_g.y}}
  ir2_s: {type: SensorScale, params: {out_range: [-1, 1]}, inputs: {x: ir2_g.y}}
  ir3_s: {type: SensorScale, params: {out_range: [-1, 1]}, inputs: {x: ir3_g.y}}
  ir4_s: {type: SensorScale, params: {out_range: [-1, 1]}, inputs: {x: ir4_g.y}}
  # [D] light 0..0.12 (0..60 lx) onto −1..1: a side counts as lit above 30 lx, the level at which
  # the gait selector sees light (preprocessing.yaml light_L), and is fully lit from 45 lx on
  ldr1_s: {type: SensorScale, params: {in_range: [0, 0.12], out_range: [-1, 1]}, inputs: {x: inputs.LDR1}}
  ldr2_s: {type: SensorScale, params: {in_range: [0, 0.12], out_range: [-1, 1]}, inputs: {x: inputs.LDR2}}
  # [G] the AMOS II gain and weights: MinimalRecurrentController's defaults (blocks/preprocessing.py)
  ir_front: {type: MinimalRecurrentController, inputs: {x_L: ir1_s.y, x_R: ir2_s.y}}
  ir_legs: {type: MinimalRecurrentController, inputs: {x_L: ir3_s.y, x_R: ir4_s.y}}
  # [D] the light pair without recurrence (self 0, cross 0: y = tanh(g·x) per side, g the [G]
  # default). With the [G] weights a side that wins holds even when both LDRs are lit, so near a
  # lamp the robot kept turning on the spot; without them it turns toward the lit side until both
  # are lit, then walks straight at the lamp
  ldr:
    type: MinimalRecurrentController
    params: {w_self: 0.0, w_cross: 0.0}
    inputs: {x_L: ldr1_s.y, x_R: ldr2_s.y}
  # [D] w_ir and ir_sides: Orienting's defaults, with their reasons (blocks/orienting.py)
  orient:
    type: Orienting
    params:
      w_ldr: 0.5                 # [D] 0.5: a full left-right light difference stops that side (u = 0),
                                 # so the robot pivots toward the lamp while the other side walks
    inputs: {IR1: ir_front.y_L, IR2: ir_front.y_R, IR3: ir_legs.y_L, IR4: ir_legs.y_R,
             LDR1: ldr.y_L, LDR2: ldr.y_R}

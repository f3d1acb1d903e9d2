# Neural motor control (spec §3–§5 [G]): the PSN routes the two CPG signals to the CTr and
# FTi paths, one VRN per side scales and reverses them for steering, the motor neurons form
# the hind-leg commands, the delay lines give every other leg its phase, and the swing gate
# keeps a leg down while its CTr signal falls. Output: 18 commands in [−1, 1], legs R1, R2,
# R3, L1, L2, L3 × joints TC, CTr, FTi.
name: motor_control
doc: Post-processed CPG signals and steering -> the 18 motor commands.

inputs:
  c_A: {doc: "post-processed CPG signal A (post1)"}
  c_B: {doc: "post-processed CPG signal B (post2)"}
  u_L: {default: -1.0, doc: "left steering input: −1 forward, +1 reversed"}
  u_R: {default: -1.0, doc: "right steering input: −1 forward, +1 reversed"}
  s: {default: 0.0, doc: "PSN switch: 0 normal, 1 swapped (sideways walking)"}

outputs:
  m: gate.m

blocks:
  psn:
    type: PSN
    inputs: {c_A: inputs.c_A, c_B: inputs.c_B, s: inputs.s}
  vrn_L:
    type: VRN
    inputs: {n11: psn.n11, u: inputs.u_L}
  vrn_R:
    type: VRN
    inputs: {n11: psn.n11, u: inputs.u_R}
  motor:
    type: MotorNeurons
    inputs: {n10: psn.n10, n11: psn.n11, vrn_L: vrn_L.out, vrn_R: vrn_R.out}
  delay:
    type: DelayLine
    # DelayLine's defaults (blocks/motor.py): tau = 18 ticks between neighbouring legs of a side
    # [G]; tau_L = 90 extra ticks of the left side [G]; initial = 0.0, what the delayed legs read
    # before the first command [D]
    inputs: {TC_L: motor.TC_L, TC_R: motor.TC_R, CTr: motor.CTr,
             FTi_middle: motor.FTi_middle, FTi_outer: motor.FTi_outer}
  gate:
    type: SwingGate
    # stance = −1.0 [G], the CTr command while the signal falls (leg down): SwingGate's default
    # (blocks/motor.py)
    inputs: {m: delay.m}

# The chaotic two-neuron CPG with adaptive chaos control (spec §1): period p from the gait
# selection, p = 0 leaves it chaotic (self-untrapping).
name: cpg
doc: Chaos-controlled two-neuron CPG.

inputs:
  p: {dtype: int64, doc: "target period; 0 = control off (chaos)"}

outputs:
  x1: cpg.x1
  x2: cpg.x2
  mu: cpg.mu

blocks:
  cpg:
    type: ChaosCPG
    # every parameter is ChaosCPG's default (blocks/cpg.py): theta1 = −3.4, theta2 = 3.8,
    # w11 = −22.0, w12 = 5.9, w21 = −6.6, w22 = 0.0 [P]; lam = 0.05, the adaptation rate λ of μ
    # [P]; x0 = (0, 0), the initial state [G]; x_reset = (0, 0), the state set on every change of
    # p, so each gait comes out the same every time [G]; 'locked' when ‖Δ‖ < lock_tol = 0.001 at
    # a control tick [D]
    inputs: {p: inputs.p}

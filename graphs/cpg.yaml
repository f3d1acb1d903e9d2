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
    params:
      theta1: -3.4               # [P]
      theta2: 3.8                # [P]
      w11: -22.0                 # [P]
      w12: 5.9                   # [P]
      w21: -6.6                  # [P]
      w22: 0.0                   # [P]
      lam: 0.05                  # [P] adaptation rate λ of μ
      x0: [0.0, 0.0]             # [G] initial state
      x_reset: [0.0, 0.0]        # [G] state set on every change of p: each gait the same every time
      lock_tol: 0.001            # [D] 'locked' when ‖Δ‖ < 0.001 at a control tick
    inputs: {p: inputs.p}

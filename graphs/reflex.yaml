# The self-protective upside-down reflex (spec §5 [D]): while the robot lies upside-down, a
# protective posture replaces the commands of the CPG path; walking resumes when UD clears.
name: reflex
doc: Motor commands -> the same, or the protective posture while upside-down.

inputs:
  m: {shape: [18], doc: "motor commands, legs R1..L3 × TC, CTr, FTi"}
  UD: {doc: "upside-down detection, 0 or 1"}

outputs:
  m: reflex.m

blocks:
  reflex:
    type: UpsideDownReflex
    # UpsideDownReflex's defaults (blocks/reflex.py): threshold = 0.5, as UD detection is 0/1 [D];
    # posture = [0.0, 1.0, −1.0], per leg TC centred, CTr raised, FTi flexed: legs folded in [D]
    inputs: {m: inputs.m, UD: inputs.UD}

# Period selection (spec §7): Table 1 of the paper [P] with a priority order [D]. Each input
# is a detector signal of preprocessing.yaml, active while above its threshold.
#
# Table 1 and the default period [P], the priority (and the reason for its order), the
# thresholds and p0 [D] are PeriodSelector's defaults, written once in blocks/selector.py
# (TABLE_1, DEFAULT_PERIOD, PRIORITY, THRESHOLD): this file sets none of them, and leaves
# force unset [D], so the sensors decide. Open-loop gait runs pin the period:
#   cpgflow run amos_wd06.yaml --set gait.selector.force=5
name: gait_selection
doc: The nine detector signals of Table 1 -> the CPG's target period p (0 = chaos).

inputs:
  upside_down: {doc: "turned upside-down: keep the current period (the reflex holds the posture)"}
  losing_contact: {doc: "losing ground contact: chaos (control off), self-untrapping"}
  predator: {doc: "attack of a predator: tripod escape"}
  strong_light: {doc: "strong light: resting"}
  light: {doc: "light: tripod gait and orienting toward the light"}
  up_slope: {doc: "upward slope: fast wave gait"}
  down_slope: {doc: "downward slope: mixture gait"}
  rough: {doc: "rough terrain, hole areas: fast wave gait"}
  level_floor: {doc: "level floor: tetrapod gait"}

outputs:
  p: selector.p

blocks:
  selector:
    type: PeriodSelector
    inputs:
      upside_down: inputs.upside_down
      losing_contact: inputs.losing_contact
      predator: inputs.predator
      strong_light: inputs.strong_light
      light: inputs.light
      up_slope: inputs.up_slope
      down_slope: inputs.down_slope
      rough: inputs.rough
      level_floor: inputs.level_floor

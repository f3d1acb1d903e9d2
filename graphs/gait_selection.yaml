# Period selection (spec §7): Table 1 of the paper [P] with a priority order [D]. Each input
# is a detector signal of preprocessing.yaml, active while above its threshold.
#
# Open-loop gait runs pin the period:  cpgflow run amos_wd06.yaml --set gait.selector.force=5
name: gait_selection
doc: The nine detector signals of Table 1 -> the CPG's target period p (0 = chaos).

inputs:
  upside_down: {doc: "turned upside-down: keep the current period (the reflex holds the posture)"}
  losing_contact: {doc: "losing ground contact: chaos (control off), self-untrapping"}
  predator: {doc: "attack of a predator: p = 4, tripod escape"}
  strong_light: {doc: "strong light: p = 1, resting"}
  light: {doc: "light: p = 4, tripod gait and orienting toward the light"}
  up_slope: {doc: "upward slope: p = 8, fast wave gait"}
  down_slope: {doc: "downward slope: p = 6, mixture gait"}
  rough: {doc: "rough terrain, hole areas: p = 8, fast wave gait"}
  level_floor: {doc: "level floor: p = 5, tetrapod gait"}

outputs:
  p: selector.p

blocks:
  selector:
    type: PeriodSelector
    params:
      # [D] highest first: protect the robot, then escape, then the light, then the terrain.
      # Rough ground ranks above the downward slope (the spec's suggestion has it below): a foot
      # in a hole tips the body 7-9° nose down for a second, and a downward-slope detection
      # there switched the fast wave off on rough ground; on a real slope the feet find the
      # ground again within seconds of its crest, rough clears and the transition gait follows
      priority: [upside_down, losing_contact, predator, strong_light, light, up_slope,
                 rough, down_slope, level_floor]
      thresholds: {}             # [D] every detector active above 0.5 (they are 0/1 flags)
      default_period: 9          # [P] no specific input: slow wave gait
      p0: 9                      # [D] 9: the default gait until the first decision
      force: null                # [D] null: the sensors decide; an int pins p (open-loop runs)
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

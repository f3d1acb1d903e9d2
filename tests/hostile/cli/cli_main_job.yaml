# `cpgflow run` without a graph (the main job): option types, graph-only options, world files,
# --set; every case fails before pybullet starts (a world is read before the run folder is made).
- id: run-main-record
  args: run --record x.npz -q
  expect: 'command line: --record x.npz: applies to a graph run (cpgflow run GRAPH), not to the main job (cpgflow run without a graph), which records into its run folder (--out)'
- id: run-main-probe
  args: run --probe neuron.y -q
  expect: 'command line: --probe neuron.y: applies to a graph run (cpgflow run GRAPH), not to the main job (cpgflow run without a graph), which records into its run folder (--out)'
- id: run-main-input
  args: run --input cli_good.npz -q
  expect: 'command line: --input cli_good.npz: applies to a graph run (cpgflow run GRAPH), not to the main job (cpgflow run without a graph), which records into its run folder (--out)'
- id: run-main-batch
  args: run --batch 2 -q
  expect: 'command line: --batch 2: applies to a graph run (cpgflow run GRAPH), not to the main job (cpgflow run without a graph), which records into its run folder (--out)'
- id: run-main-seconds-nan
  args: run --seconds nan -q
  expect: 'command line: --seconds nan: expected a finite number'
- id: run-main-seconds-inf
  args: run --seconds inf -q
  expect: 'command line: --seconds inf: expected a finite number'
- id: run-main-seconds-negative
  args: run --seconds -5 -q
  expect: 'command line: --seconds -5: expected a number >= 0'
- id: run-main-seconds-word
  args: run --seconds long -q
  expect: 'command line: --seconds long: expected a number'
- id: run-main-ticks-and-seconds
  args: run --ticks 10 --seconds 1 -q
  expect: 'command line: --ticks 10: give --ticks or --seconds, not both'
- id: run-main-seed-negative
  args: run --seed -1 -q
  expect: 'command line: --seed -1: a seed is an integer from 0 to 4294967295'
- id: run-main-out-is-a-file
  args: run --out cli_stim.yaml --seconds 1 -q
  expect: 'command line: --out cli_stim.yaml: is a file, not a folder'
- id: run-main-world-missing
  args: run --world nowhere --seconds 1 -q --out /tmp/cpgflow-hostile-never/m
  expect: 'command line: --world nowhere: no world ''nowhere'' (shipped worlds: flat, learn_escape, learn_slope, light, obstacles, parcours, predator, rough, scenario_default, scenario_level, scenario_light, scenario_obstacles, scenario_predator, scenario_predator_ir7, scenario_rough, scenario_slope_down, scenario_slope_up, scenario_strong_light, scenario_trap, slope_down, slope_up, strong_light, trap, trap_slot, trap_trench)'
- id: run-main-world-bad-yaml
  args: run --world cli_world_bad_yaml.yaml --seconds 1 -q --out /tmp/cpgflow-hostile-never/m
  expect: 'cli_world_bad_yaml.yaml:4:1: invalid YAML: expected '','' or '']'', but got ''<stream end>'''
- id: run-main-world-unknown-field
  args: run --world cli_world_unknown_field.yaml --seconds 1 -q --out /tmp/cpgflow-hostile-never/m
  expect: 'cli_world_unknown_field.yaml:2:1: unknown field ''terrian'' in world'
- id: run-main-world-list
  args: run --world cli_world_list.yaml --seconds 1 -q --out /tmp/cpgflow-hostile-never/m
  expect: 'cli_world_list.yaml:1:1: a world file must be a mapping'
- id: run-main-world-utf16
  args: run --world cli_world_utf16.yaml --seconds 1 -q --out /tmp/cpgflow-hostile-never/m
  expect: 'cli_world_utf16.yaml:1:1: the file is UTF-16 text: save it as UTF-8'
- id: run-main-world-folder
  args: run --world ../files --seconds 1 -q --out /tmp/cpgflow-hostile-never/m
  expect: '../files: world file is a folder'
- id: run-main-world-dev-zero
  args: run --world /dev/zero --seconds 1 -q --out /tmp/cpgflow-hostile-never/m
  expect: '/dev/zero: world file is not a regular file (a device, FIFO or socket)'
- id: run-main-set-typo
  args: run --set controller.joints.backbon=1 --seconds 1 -q --out /tmp/cpgflow-hostile-never/m
  expect: 'command line: --set controller.joints.backbon=1: no block named ''joints'' in subgraph ''controller'' — did you mean ''orient''?'
- id: run-main-set-no-dot
  args: run --set backbone=1 --seconds 1 -q --out /tmp/cpgflow-hostile-never/m
  expect: 'command line: --set backbone=1: expected BLOCK.PARAM=VALUE'
- id: run-main-set-nan
  args: run --set robot.seed=.nan --seconds 1 -q --out /tmp/cpgflow-hostile-never/m
  expect: 'command line: --set robot.seed=.nan: block ''robot'': AMOSWD06 parameter ''seed'': must be finite, got .nan'
- id: run-main-world-nan-x0
  args: run --world cli_world_nan.yaml --seconds 1 -q --out /tmp/cpgflow-hostile-never/m
  expect: 'cli_world_nan.yaml:3:7: terrain.x0: Input should be a finite number'
- id: run-main-world-bool
  args: run --world cli_world_bool.yaml --seconds 1 -q --out /tmp/cpgflow-hostile-never/m
  expect: 'cli_world_bool.yaml:3:14: terrain.segments.0: holes: expects a number, got true (a bool is not a number)'
- id: run-main-world-seed
  args: run --world cli_world_seed.yaml --seconds 1 -q --out /tmp/cpgflow-hostile-never/m
  expect: 'cli_world_seed.yaml:3:9: terrain.seed: Input should be greater than or equal to 0'
- id: run-main-world-empty
  args: run --world cli_world_empty.yaml --seconds 1 -q --out /tmp/cpgflow-hostile-never/m
  expect: 'cli_world_empty.yaml:1:1: a world file must be a mapping'
- id: run-main-tick-abbrev
  args: run --tick 5 -q
  expect: 'command line: unrecognized arguments: --tick'
- id: run-main-world-abbrev
  args: run --wor flat -q
  expect: 'command line: unrecognized arguments: --wor'
- id: run-main-set-seed-big
  args: run --set robot.seed=99999999999999999999 --seconds 1 -q --out /tmp/cpgflow-hostile-never/m
  expect: 'command line: --set robot.seed=99999999999999999999: block ''robot'': AMOSWD06 parameter ''seed'': 99999999999999999999 does not fit in a 64-bit int'
- id: run-main-ticks-negative
  args: run --ticks -1 -q
  expect: 'command line: --ticks -1: expected an integer >= 0'
- id: run-main-gui-value
  args: run --gui=yes -q
  expect: 'command line: --gui: ignored explicit argument ''yes'''
- id: run-main-out-under-a-file
  args: run --out cli_stim.yaml/runs --seconds 1 -q
  expect: 'command line: --out cli_stim.yaml/runs: ''cli_stim.yaml'' is a file, not a folder'
- id: world_negative_obstacle_size
  args: run --world cli_world_bad_size.yaml --seconds 1 -q --out /tmp/cpgflow-hostile-never/m
  expect: 'cli_world_bad_size.yaml:3:5: obstacles.0: size must be positive, got [0.2, -0.1, 0.1]'

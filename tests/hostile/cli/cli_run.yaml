# `cpgflow run GRAPH`: option types, options that do not apply, --set, --input files, --record,
# --probe; every case fails before the first tick (cwd: tests/hostile/files).
- id: run-seed-negative
  args: run ../../graphs/valid/loop.yaml --seed -1 -q
  expect: 'command line: --seed -1: a seed is an integer from 0 to 4294967295'
- id: run-seed-too-big
  args: run ../../graphs/valid/loop.yaml --seed 4294967296 -q
  expect: 'command line: --seed 4294967296: a seed is an integer from 0 to 4294967295'
- id: run-seed-float
  args: run ../../graphs/valid/loop.yaml --seed 1.5 -q
  expect: 'command line: --seed 1.5: a seed is an integer from 0 to 4294967295'
- id: run-seed-word
  args: run ../../graphs/valid/loop.yaml --seed True -q
  expect: 'command line: --seed True: a seed is an integer from 0 to 4294967295'
- id: run-ticks-negative
  args: run ../../graphs/valid/loop.yaml --ticks -5 -q
  expect: 'command line: --ticks -5: expected an integer >= 0'
- id: run-ticks-float
  args: run ../../graphs/valid/loop.yaml --ticks 2.5 -q
  expect: 'command line: --ticks 2.5: expected an integer'
- id: run-ticks-exponent
  args: run ../../graphs/valid/loop.yaml --ticks 1e3 -q
  expect: 'command line: --ticks 1e3: expected an integer'
- id: run-ticks-nan
  args: run ../../graphs/valid/loop.yaml --ticks nan -q
  expect: 'command line: --ticks nan: expected an integer'
- id: run-batch-zero
  args: run ../../graphs/valid/loop.yaml --batch 0 -q
  expect: 'command line: --batch 0: expected an integer >= 1'
- id: run-batch-negative
  args: run ../../graphs/valid/loop.yaml --batch -3 -q
  expect: 'command line: --batch -3: expected an integer >= 1'
- id: run-batch-bool
  args: run ../../graphs/valid/loop.yaml --batch true -q
  expect: 'command line: --batch true: expected an integer'
- id: run-graph-seconds
  args: run ../../graphs/valid/loop.yaml --seconds 5 -q
  expect: 'command line: --seconds 5: applies to the main job (cpgflow run without a graph), not to a graph; a graph runs --ticks'
- id: run-graph-world
  args: run ../../graphs/valid/loop.yaml --world flat -q
  expect: 'command line: --world flat: applies to the main job (cpgflow run without a graph), not to a graph; a graph runs --ticks'
- id: run-graph-out
  args: run ../../graphs/valid/loop.yaml --out /tmp/cpgflow-hostile-never/x -q
  expect: 'command line: --out /tmp/cpgflow-hostile-never/x: applies to the main job (cpgflow run without a graph), not to a graph; a graph runs --ticks'
- id: run-graph-gui
  args: run ../../graphs/valid/loop.yaml --gui -q
  expect: 'command line: --gui: applies to the main job (cpgflow run without a graph), not to a graph; a graph runs --ticks'
- id: run-set-nan
  args: run ../../graphs/valid/loop.yaml --set gain.k=.nan -q
  expect: 'command line: --set gain.k=.nan: block ''gain'': Gain parameter ''k'': must be finite, got .nan'
- id: run-set-inf
  args: run ../../graphs/valid/loop.yaml --set gain.k=.inf -q
  expect: 'command line: --set gain.k=.inf: block ''gain'': Gain parameter ''k'': must be finite, got .inf'
- id: run-set-nan-word
  args: run ../../graphs/valid/loop.yaml --set gain.k=nan -q
  expect: 'command line: --set gain.k=nan: block ''gain'': Gain parameter ''k'': expects a number, got the string ''nan'''
- id: run-set-typo-param
  args: run ../../graphs/valid/loop.yaml --set gain.kk=1 -q
  expect: 'command line: --set gain.kk=1: block ''gain'': Gain has no parameter ''kk'' — did you mean ''k''?'
- id: run-set-typo-block
  args: run ../../graphs/valid/loop.yaml --set gian.k=1 -q
  expect: 'command line: --set gian.k=1: no block named ''gian'' in graph ''loop'' — did you mean ''gain''?'
- id: run-set-no-value
  args: run ../../graphs/valid/loop.yaml --set gain.k -q
  expect: 'command line: --set gain.k: expected BLOCK.PARAM=VALUE'
- id: run-set-empty-param
  args: run ../../graphs/valid/loop.yaml --set gain.=1 -q
  expect: 'command line: --set gain.=1: expected BLOCK.PARAM=VALUE'
- id: run-set-bool-int
  args: run ../../graphs/valid/loop.yaml --set sum.n=true -q
  expect: 'command line: --set sum.n=true: block ''sum'': Sum parameter ''n'': expects an int, got the bool true (a bool is not a number)'
- id: run-set-string
  args: run ../../graphs/valid/loop.yaml --set gain.k=strong -q
  expect: 'command line: --set gain.k=strong: block ''gain'': Gain parameter ''k'': expects a number, got the string ''strong'''
- id: run-set-list
  args: run ../../graphs/valid/loop.yaml --set gain.k=[1,2] -q
  expect: 'command line: --set gain.k=[1,2]: block ''gain'': Gain parameter ''k'': Input should be a valid number (got [1, 2])'
- id: run-input-npy
  args: run cli_stim.yaml --input cli_input.npy --ticks 10 -q
  expect: 'cli_input.npy: a single .npy array; --input takes an .npz archive with one array per graph input (np.savez(path, NAME=array)); the graph''s inputs: stimulus'
- id: run-input-truncated
  args: run cli_stim.yaml --input cli_truncated.npz --ticks 10 -q
  expect: 'cli_truncated.npz: not an .npz archive of arrays (np.savez): File is not a zip file'
- id: run-input-bad-crc
  args: run cli_stim.yaml --input cli_badcrc.npz --ticks 10 -q
  expect: 'cli_badcrc.npz: key ''stimulus'': cannot read its array: Bad CRC-32 for file ''stimulus.npy'''
- id: run-input-empty
  args: run cli_stim.yaml --input cli_empty.npz --ticks 10 -q
  expect: 'cli_empty.npz: not an .npz archive of arrays (np.savez): the file is empty'
- id: run-input-strings
  args: run cli_stim.yaml --input cli_strings.npz --ticks 3 -q
  expect: 'cli_strings.npz: key ''stimulus'': holds <U1 values; an input is numbers'
- id: run-input-wrong-key
  args: run cli_stim.yaml --input cli_wrongkey.npz --ticks 10 -q
  expect: 'cli_wrongkey.npz: key ''stimulu'' is no input of the graph — did you mean ''stimulus''? (its inputs: stimulus)'
- id: run-input-wrong-shape
  args: run cli_stim.yaml --input cli_wrongshape.npz --ticks 10 -q
  expect: 'cli_wrongshape.npz: graph input ''stimulus'': expected shape (10, 1) or (10,), got (10, 3, 2)'
- id: run-input-nan
  args: run cli_stim.yaml --input cli_nan.npz --ticks 4 -q
  expect: 'cli_nan.npz: key ''stimulus'': non-finite value nan at index (2,)'
- id: run-input-inf
  args: run cli_stim.yaml --input cli_inf.npz --ticks 2 -q
  expect: 'cli_inf.npz: key ''stimulus'': non-finite value inf at index (1,)'
- id: run-input-short
  args: run cli_stim.yaml --input cli_short.npz --ticks 10 -q
  expect: 'cli_short.npz: graph input ''stimulus'': expected shape (10, 1) or (10,), got (5,)'
- id: run-input-complex
  args: run cli_stim.yaml --input cli_complex.npz --ticks 1 -q
  expect: 'cli_complex.npz: key ''stimulus'': holds complex128 values; an input is numbers'
- id: run-input-no-keys
  args: run cli_stim.yaml --input cli_nokeys.npz --ticks 1 -q
  expect: 'cli_nokeys.npz: no key ''stimulus'': graph input ''stimulus'' has no default'
- id: run-input-object
  args: run cli_stim.yaml --input cli_object.npz --ticks 2 -q
  expect: 'cli_object.npz: key ''stimulus'': cannot read its array: Object arrays cannot be loaded when allow_pickle=False'
- id: run-input-text
  args: run cli_stim.yaml --input cli_text.npz --ticks 2 -q
  expect: 'cli_text.npz: not an .npz archive of arrays (np.savez): This file contains pickled (object) data. If you trust the file you can load it unsafely using the `allow_pickle=` keyword argument or `pickle.load()`.'
- id: run-input-zip-not-npy
  args: run cli_stim.yaml --input cli_zip_not_npy.npz --ticks 2 -q
  expect: 'cli_zip_not_npy.npz: key ''stimulus'': not an array (np.save format) but 12 other bytes'
- id: run-input-missing
  args: run cli_stim.yaml --input nothere.npz --ticks 2 -q
  expect: 'command line: --input nothere.npz: no such file'
- id: run-input-folder
  args: run cli_stim.yaml --input . --ticks 2 -q
  expect: 'command line: --input .: is not a regular file'
- id: run-input-none
  args: run cli_stim.yaml --ticks 2 -q
  expect: 'command line: graph input ''stimulus'' (float64) has no default: give --input FILE.npz with an array ''stimulus'''
- id: run-input-graph-without-inputs
  args: run ../../graphs/valid/loop.yaml --input cli_good.npz --ticks 2 -q
  expect: 'cli_good.npz: key ''stimulus'' is no input of the graph (its inputs: none)'
- id: run-record-missing-folder
  args: run ../../graphs/valid/loop.yaml --record /nonexistent-cli/rec.npz -q
  expect: 'command line: --record /nonexistent-cli/rec.npz: no folder ''/nonexistent-cli'''
- id: run-record-is-a-folder
  args: run ../../graphs/valid/loop.yaml --record /tmp -q
  expect: 'command line: --record /tmp: is a folder, not a file'
- id: run-record-under-a-file
  args: run ../../graphs/valid/loop.yaml --record cli_stim.yaml/rec.npz -q
  expect: 'command line: --record cli_stim.yaml/rec.npz: ''cli_stim.yaml'' is no folder'
- id: run-record-proc
  args: run ../../graphs/valid/loop.yaml --record /proc/rec.npz -q
  expect: 'command line: --record /proc/rec.npz: cannot write in ''/proc'': No such file or directory'
- id: run-probe-unknown
  args: run ../../graphs/valid/loop.yaml --probe neuron.z -q
  expect: 'command line: --probe neuron.z: ''neuron.z'': TanhNeuron block ''neuron'' has no output ''z'' (outputs: y)'
- id: run-probe-no-port
  args: run ../../graphs/valid/loop.yaml --probe neuron -q
  expect: 'command line: --probe neuron: ''neuron'' is not a ''block.port'' reference (or ''inputs.NAME'', ''sub.port'')'
- id: run-missing-graph
  args: run nothere.yaml -q
  expect: 'nothere.yaml: cannot read graph file: No such file or directory'
- id: run-unknown-option
  args: run ../../graphs/valid/loop.yaml --tick 5
  expect: 'command line: unrecognized arguments: --tick 5'
- id: run-ticks-no-value
  args: run ../../graphs/valid/loop.yaml --ticks
  expect: 'command line: --ticks: expected one argument'
- id: run-overflow-inf
  args: run cli_overflow.yaml --ticks 3 -q
  expect: 'cli_overflow.yaml:8:5: non-finite value: block ''gain'' (Gain) output ''y'' is inf at tick 0, instance 0: the first in this run (nonfinite=''warn'' reports it and runs on, ''ignore'' does not check)'
- id: run-set-subgraph-typo
  args: run amos_wd06.yaml --ticks 2 -q --set gait.selector.forse=4
  expect: 'command line: --set gait.selector.forse=4: block ''gait.selector'': PeriodSelector has no parameter ''forse'' — did you mean ''force''?'
- id: run-seed-empty
  args: run ../../graphs/valid/loop.yaml --seed= -q
  expect: 'command line: --seed : a seed is an integer from 0 to 4294967295'
- id: run-nonfinite-bad
  args: run cli_overflow.yaml --nonfinite skip -q
  expect: 'command line: --nonfinite: invalid choice: ''skip'' (choose from ''raise'', ''warn'', ''ignore'')'

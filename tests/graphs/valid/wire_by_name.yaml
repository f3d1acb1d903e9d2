# "*" connects every input not wired explicitly to the same-named output of one block (or of
# the graph's inputs); a probe 'block.*' records every output of that block.
name: wire_by_name
inputs:
  a: {default: 1.0}
  b: {default: 2.0}
blocks:
  pair: {graph: sum_pair.yaml, inputs: {"*": inputs}}
  gain: {type: Gain, params: {k: 2.0}, inputs: {u: pair.y}}
outputs: {y: gain.y}
probes: [pair.*, gain.*]

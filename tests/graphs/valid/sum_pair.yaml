# a subgraph with two inputs named like the including graph's inputs
name: sum_pair
inputs: {a: null, b: null}
blocks:
  add: {type: Sum, params: {n: 2}, inputs: {in0: inputs.a, in1: inputs.b}}
outputs: {y: add.y}

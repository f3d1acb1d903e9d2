# A subgraph: two coupled tanh neurons driven by one exposed input.
name: neuron_pair
inputs:
  drive: {dtype: float64, doc: external drive to both neurons}
outputs:
  a: n1.y
  b: n2.y
blocks:
  mix1:
    type: Sum
    params: {n: 2, weights: [1.0, -0.5]}
    inputs: {in0: inputs.drive, in1: n2.y}
  n1:
    type: TanhNeuron
    params: {w: 2.0}
    inputs: {x: mix1.y}
  mix2:
    type: Sum
    params: {n: 2, weights: [1.0, 0.8]}
    inputs: {in0: inputs.drive, in1: n1.y}
  n2:
    type: TanhNeuron
    params: {w: 1.5, b: 0.1}
    inputs: {x: mix2.y}

# Two instances of one subgraph, an override, a slower block and a graph input.
name: composed
dt: 0.037
inputs:
  stimulus: {dtype: float64, default: 0.2, doc: drive of the first pair}
blocks:
  left:
    graph: neuron_pair.yaml
    params: {n1.w: 3.0}
    inputs: {drive: inputs.stimulus}
  right:
    graph: neuron_pair.yaml
    inputs: {drive: left.a}
  slow:
    type: TanhNeuron
    rate: 4
    inputs: {x: right.b}
outputs:
  out: slow.y
probes: [left.a, right.n2.y, slow.y]

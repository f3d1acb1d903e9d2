# A variant of loop.yaml: the tanh neuron swapped for a sigmoid neuron, the gain dropped and
# replaced by a slower one; everything else comes from the base file.
extends: loop.yaml
name: loop_variant
remove: [gain]
blocks:
  neuron:
    type: SigmoidNeuron
    inputs: {x: sum.y}
  gain:
    type: Gain
    params: {k: -1.0}
    rate: 2
    inputs: {u: delay.y}
probes: [gain.y]

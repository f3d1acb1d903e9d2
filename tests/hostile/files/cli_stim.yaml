# A graph with one input, driven by the --input files of the CLI corpus (tests/hostile/cli/cli.yaml).
name: stim
inputs:
  stimulus: {dtype: float64, doc: drive of the neuron}
blocks:
  neuron:
    type: TanhNeuron
    inputs: {x: inputs.stimulus}
outputs:
  y: neuron.y

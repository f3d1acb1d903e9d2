# A block named by import path instead of its registered name.
name: import_path
blocks:
  c: {type: "cpgflow.blocks.arithmetic:Constant", params: {value: 1.0}}
  n: {type: "cpgflow.blocks.neurons:TanhNeuron", inputs: {x: c.y}}
probes: [n.y]

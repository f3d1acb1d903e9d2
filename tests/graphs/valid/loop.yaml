# The 5-block recurrent loop of the benchmark: const -> sum -> tanh -> delay -> gain -> sum.
name: loop
doc: A recurrent loop broken by a unit delay.
blocks:
  drive:
    type: Constant
    params: {value: 0.5}
  sum:
    type: Sum
    params: {n: 2}
    inputs: {in0: drive.y, in1: gain.y}
  neuron:
    type: TanhNeuron
    inputs: {x: sum.y}
  delay:
    type: UnitDelay
    inputs: {u: neuron.y}
  gain:
    type: Gain
    params: {k: 1.5}
    inputs: {u: delay.y}
outputs:
  y: neuron.y
probes: [neuron.y, sum.y]

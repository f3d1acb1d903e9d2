# The smallest recurrent network: a tanh neuron fed back through a unit delay and a gain.
# It is the benchmark graph (a) of benchmarks/bench_scheduler.py.
name: recurrent_loop
doc: const(0.5) -> sum -> tanh -> unit delay -> gain(1.5) -> back into the sum
blocks:
  drive:
    type: Constant
    params: {value: 0.5}
  sum:
    type: Sum                    # two summands (n = 2: Sum's default, blocks/arithmetic.py)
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
probes: [neuron.y]

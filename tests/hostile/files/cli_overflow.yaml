# A graph whose output overflows to inf on its first tick: `cpgflow run` must stop and name it.
name: overflow
blocks:
  big:
    type: Constant
    params: {value: 1.0e+308}
  gain:
    type: Gain
    params: {k: 10.0}
    inputs: {u: big.y}
outputs:
  y: gain.y

# A graph whose state overflows to inf on its first tick: `cpgflow run` must stop and name it.
name: overflow
blocks:
  big:
    type: Constant
    params: {value: 1.0e+308}
  gain:
    type: Gain
    params: {k: 10.0}
    inputs: {u: big.y}
  delay:
    type: UnitDelay
    inputs: {u: gain.y}
outputs:
  y: delay.y

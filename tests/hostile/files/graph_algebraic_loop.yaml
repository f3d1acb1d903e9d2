blocks:
  a: {type: Gain, inputs: {u: b.y}}
  b: {type: Gain, inputs: {u: a.y}}

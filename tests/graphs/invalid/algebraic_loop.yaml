blocks:
  drive: {type: Constant, params: {value: 0.5}}
  sum:
    type: Sum
    inputs: {in0: drive.y, in1: gain.y}
  gain:
    type: Gain
    inputs: {u: sum.y}

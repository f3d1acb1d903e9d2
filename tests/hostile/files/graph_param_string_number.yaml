blocks:
  src: {type: Constant}
  gain: {type: Gain, params: {k: "1.5"}, inputs: {u: src.y}}

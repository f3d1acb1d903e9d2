blocks:
  src: {type: Constant}
  gain: {type: Gain, params: {k: "nan"}, inputs: {u: src.y}}

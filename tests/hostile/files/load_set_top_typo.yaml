blocks:
  part: {graph: load_set_part.yaml}
  gain: {type: Gain, inputs: {u: part.y}}

# the merge with an override loads: the error is the overriding type
blocks:
  base: &g {type: Constant, params: {value: 1.0}}
  drive: {<<: *g, type: Nope}

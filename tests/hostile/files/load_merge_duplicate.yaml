blocks:
  base: &g {type: Constant, params: {value: 1.0}}
  drive: {<<: *g, rate: 2, rate: 3}

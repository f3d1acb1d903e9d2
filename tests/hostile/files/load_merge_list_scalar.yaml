blocks:
  base: &g {type: Constant}
  drive: {<<: [*g, 3]}

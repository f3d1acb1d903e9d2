blocks:
  drive: {type: "a:b:c"}

blocks:
  drive: {type: "a:"}

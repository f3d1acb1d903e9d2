blocks:
  drive: {type: ""}

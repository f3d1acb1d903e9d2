blocks:
  drive: {type: "cpgflow.blocks:Nope"}

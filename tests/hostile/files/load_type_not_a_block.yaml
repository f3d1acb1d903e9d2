blocks:
  run: {type: "os:system"}

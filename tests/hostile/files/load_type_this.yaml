# would print the Zen of Python if imported
blocks:
  zen: {type: "this:s"}

# would open a web browser if imported
blocks:
  fly: {type: "antigravity:Fly"}

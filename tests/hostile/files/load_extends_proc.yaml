extends: /proc/self/environ
blocks:
  drive: {type: Constant}

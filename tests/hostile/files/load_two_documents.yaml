blocks:
  drive: {type: Constant, params: {value: 1.0}}
---
blocks:
  drive: {type: Constant, params: {value: 1.0}}

blocks:
  period: {type: Constant, params: {value: 4, dtype: int64}}
  gain:
    type: Gain
    inputs: {u: period.y}

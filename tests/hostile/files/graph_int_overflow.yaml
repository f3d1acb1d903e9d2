blocks:
  sel:
    type: PeriodSelector
    params: {p0: 100000000000000000000}

blocks:
  sel:
    type: PeriodSelector
    params: {force: true}

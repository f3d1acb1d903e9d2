blocks:
  sel:
    type: PeriodSelector
    params:
      thresholds: {light: .nan}

blocks:
  sel:
    type: PeriodSelector
    params:
      periods: {predator: true}

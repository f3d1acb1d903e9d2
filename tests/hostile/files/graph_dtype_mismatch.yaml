blocks:
  sel: {type: PeriodSelector}
  g:
    type: Gain
    inputs: {u: sel.p}

blocks:
  drive: {type: Constant, doc: 2026-13-45}

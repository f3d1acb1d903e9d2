# Detector robustness: every Table 1 scenario × 5 sensor-noise seeds × three settings of the
# losing-contact detector (the one-leg-without-ground level, its release kept at the shipped 0.3)
# and of the rough-ground detector (the uneven-contact level, its release kept at 0.2). Which
# settings keep every scenario passing, across seeds?
#
#   cpgflow sweep examples/sweeps/detectors.yaml --out runs/detectors
#   cpgflow sweep-plot runs/detectors --rate passed --by controller.pre.losing_contact.threshold
#
# 12 scenarios × 5 seeds × 3 × 3 = 540 closed-loop runs of 32-120 simulated seconds: about two
# hours on 2 cores; on a cluster, add --scheduler tcp://HOST:8786.
name: detectors
run: scenario
axes:
  name: [level_floor, up_slope, down_slope, rough, losing_contact, light, strong_light, obstacles,
         upside_down, predator_aw, predator_ir7, default]
  controller.pre.losing_contact.threshold: [0.5, 0.6, 0.7]
  controller.pre.uneven_contact.threshold: [0.3, 0.4, 0.5]
  seed: {range: [0, 4]}
metrics: [passed, simulated_s]
report:
  rate: passed
  by: [controller.pre.losing_contact.threshold, controller.pre.uneven_contact.threshold]
  title: "Table 1 scenarios passed (5 seeds × 12 scenarios per setting)"

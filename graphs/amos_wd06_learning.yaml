# The AMOS-WD06 controller with the learning neuron (spec §8) in place of the fixed period
# selector: the same sensors, modules and outputs as amos_wd06.yaml (see there for the sensor
# units and the signal flow); only `gait` differs. The learning neuron reads the filtered
# inclinometer and gyro signals of preprocessing and the motor current I.
#
# The upside-down reflex still holds the posture; the other Table 1 stimuli are not used here.
extends: amos_wd06.yaml
name: amos_wd06_learning
doc: AMOS-WD06 controller with the learning neuron selecting the period (Steingrube et al. 2010).

inputs:
  I: {default: 0.0, unit: A, doc: "total motor current (the learning neuron's error)"}

blocks:
  gait:                          # replaces the fixed selector of amos_wd06.yaml
    graph: gait_learning.yaml
    inputs: {"*": pre, I: inputs.I}   # pitch, gyro from preprocessing

probes: [gait.v, gait.e, gait.learner.w]

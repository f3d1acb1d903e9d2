# The AMOS-WD06 controller learning an escape gait (the paper's second learning example): the
# learning neuron of gait_learning_escape.yaml in place of the fixed selector of amos_wd06.yaml.
# Only `gait` differs; the upside-down reflex still holds the posture.
extends: amos_wd06.yaml
name: amos_wd06_learning_escape
doc: AMOS-WD06 controller learning to escape a predator with a fast gait (Steingrube et al. 2010).

blocks:
  gait:                          # replaces the fixed selector of amos_wd06.yaml
    graph: gait_learning_escape.yaml
    inputs: {"*": pre, IR7: inputs.IR7}   # predator, gyro from preprocessing

probes: [gait.v, gait.e, gait.learner.w]

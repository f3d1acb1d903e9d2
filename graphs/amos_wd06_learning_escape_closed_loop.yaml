# The closed loop of amos_wd06_closed_loop.yaml with the escape-learning controller
# (amos_wd06_learning_escape.yaml: the learning neuron learns a fast gait from pain): the robot, its
# sensor and actuator interfaces are the base's. A replacing block replaces the whole entry, so
# the controller's robot-specific parameter and its wiring are repeated here;
# tests/experiments/test_learning_closed_loop.py checks that they stay the base's.
#
#   cpgflow run amos_wd06_learning_escape_closed_loop.yaml --ticks 8100 --set robot.world=learn_escape
#   cpgflow experiment learning                   # also runs this second example
extends: amos_wd06_closed_loop.yaml
name: amos_wd06_learning_escape_closed_loop
doc: AMOS-WD06 in pybullet learning to escape a predator with a fast gait (Steingrube et al. 2010).

blocks:
  controller:
    graph: amos_wd06_learning_escape.yaml
    params:                          # as amos_wd06_closed_loop.yaml (see there for why)
      motor.delay.initial: -1.0
    inputs: {"*": sensors}

# The closed loop of amos_wd06_closed_loop.yaml with the learning controller
# (amos_wd06_learning.yaml: the learning neuron of spec §8 selects the period): the robot, its
# sensor and actuator interfaces are the base's. A replacing block replaces the whole entry, so
# the controller's robot-specific parameter and its wiring are repeated here;
# tests/experiments/test_learning_closed_loop.py checks that they stay the base's.
#
#   cpgflow run amos_wd06_learning_closed_loop.yaml --ticks 8100 --set robot.world=learn_slope
#   cpgflow experiment learning                   # Fig. 4B: learning, then the learned weights
extends: amos_wd06_closed_loop.yaml
name: amos_wd06_learning_closed_loop
doc: AMOS-WD06 in pybullet with the learning neuron choosing the gait (Steingrube et al. 2010, Fig. 4).

blocks:
  controller:
    graph: amos_wd06_learning.yaml
    params:                          # as amos_wd06_closed_loop.yaml (see there for why)
      motor.delay.initial: -1.0
    inputs: {"*": sensors}

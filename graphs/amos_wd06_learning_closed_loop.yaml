# The closed loop of amos_wd06_closed_loop.yaml with the learning controller
# (amos_wd06_learning.yaml: the learning neuron of spec §8 selects the period): the robot, its
# sensor interface and its joint targets are the base's. A replacing block replaces the whole
# entry, so the controller's robot-specific parameters and its 20 inputs are repeated here;
# tests/test_learning_closed_loop.py checks that they stay the base's.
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
      joints.tc_front: [-5.0, 35.0]
      joints.tc_middle: [-20.0, 20.0]
      joints.tc_hind: [-35.0, 5.0]
      joints.ctr: [-25.0, 10.0]
      joints.fti: [10.0, 10.0]
      motor.delay.initial: -1.0
    inputs: {FC1: sensors.FC1, FC2: sensors.FC2, FC3: sensors.FC3, FC4: sensors.FC4,
             FC5: sensors.FC5, FC6: sensors.FC6, LDR1: sensors.LDR1, LDR2: sensors.LDR2,
             IR1: sensors.IR1, IR2: sensors.IR2, IR3: sensors.IR3, IR4: sensors.IR4,
             IR5: sensors.IR5, IR6: sensors.IR6, IR7: sensors.IR7, GR: sensors.GR, IM: sensors.IM,
             I: sensors.I, UD: sensors.UD, AW: sensors.AW}

# The controller's 18 motor commands (amos_wd06.yaml) -> the robot's 19 joint targets, the
# counterpart of sensor_interface.yaml: the controller stays robot-agnostic; swap this file, not
# the controller, for another robot.
#
#   m        motor commands in [−1, 1], legs R1, R2, R3, L1, L2, L3 × TC, CTr, FTi
#   targets  rad, the robot's joints R1_TC, R1_CTr, ..., L3_FTi, BJ (robots/block.py AMOSWD06)
#
# The joint windows are the robot model's [D] (spec §5: "the robot model's geometry decides the
# final windows"), from their one definition, robots/model.py JOINT_WINDOWS, which says why each
# is what it is (FTi, for one, is held at its neutral 10°: the stance feet stay on the ground);
# the AMOS II windows [G] (JointMapping's defaults) belong to another robot's geometry. The
# backbone joint is held still [G] (AMOSWD06Joints.backbone: 0°).
name: actuator_interface
doc: AMOS-WD06 motor commands -> the robot's joint targets in rad.

inputs:
  m: {doc: "motor commands in [−1, 1], legs R1..L3 × TC, CTr, FTi"}

outputs:
  targets: joints.targets

blocks:
  joints:
    type: AMOSWD06Joints         # windows: the robot model's
    inputs: {m: inputs.m}

# The controller's 18 motor commands (amos_wd06.yaml) -> the robot's 19 joint targets, the
# counterpart of sensor_interface.yaml: the controller stays robot-agnostic; swap this file, not
# the controller, for another robot.
#
#   m        motor commands in [−1, 1], legs R1, R2, R3, L1, L2, L3 × TC, CTr, FTi
#   targets  rad, the robot's joints R1_TC, R1_CTr, ..., L3_FTi, BJ (robots/block.py AMOSWD06)
#
# The joint windows are the robot model's [D] (spec §5: "the robot model's geometry decides the
# final windows"), from their one definition, robots/model.py JOINT_WINDOWS, which says why each
# is what it is; the AMOS II windows [G] (JointMapping's defaults) belong to another robot's
# geometry. The backbone joint is held still [G] (AMOSWD06Joints.backbone: 0°).
name: actuator_interface
doc: AMOS-WD06 motor commands -> the robot's joint targets in rad.

inputs:
  m: {shape: [18], doc: "motor commands in [−1, 1], legs R1..L3 × TC, CTr, FTi"}

outputs:
  targets: joints.targets

blocks:
  joints:
    type: cpgflow.robots.actuators:AMOSWD06Joints
    params:
      # TEMPORARY, until robots' JOINT_WINDOWS holds FTi (10, 10) (its owner's change): then this
      # table equals the default and tests/robots/test_single_source.py asks to delete it.
      # [D] FTi held at the neutral 10°. Six stiff legs on flat ground are statically
      # indeterminate: a few mm of foot height decide which legs carry the body. With the
      # model's full 0..20° (1 cm of foot height, out of step with CTr: the FTi neurons put the
      # foot lowest at lift-off) stance legs hovered half the time and the foot contacts read
      # 3 of 6 feet off on level floor ("rough terrain"); with a 10° window (AMOS II's width)
      # still 2.7. Held, a stance leg is on the ground 75-90 % of its stance
      # (`cpgflow experiment gaits`; the tuning is told in experiments/closed_loop.py)
      windows:
        front:  {TC: [-5.0, 35.0],  CTr: [-25.0, 10.0], FTi: [10.0, 10.0]}
        middle: {TC: [-20.0, 20.0], CTr: [-25.0, 10.0], FTi: [10.0, 10.0]}
        hind:   {TC: [-35.0, 5.0],  CTr: [-25.0, 10.0], FTi: [10.0, 10.0]}
    inputs: {m: inputs.m}

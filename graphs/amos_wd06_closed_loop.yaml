# The closed loop of the paper (Fig. 1): the simulated AMOS-WD06 in its world, its sensors
# scaled to the controller's units, the neural controller, and its joint targets back to the
# robot. No UnitDelay is needed: the robot block has no direct feedthrough (its outputs at tick
# t are the readings after the physics of tick t − 1; the physics step is the loop's delay).
#
#   robot ─► sensors ─► controller ─► targets ─┐
#     ▲                                         │
#     └─────────────────────────────────────────┘
#
# Rates: one tick is one control period of steps_per_tick physics steps of time_step s. The
# graph's dt must equal time_step · steps_per_tick (the experiments set it from the robot).
# Here 9 steps of 1/243 s = 1/27 s, the controller's tick (amos_wd06.yaml, [G]), so its
# time constants in ticks mean the seconds its files say.
#
#   cpgflow run                                   # the main job: this graph in the parcours
#   cpgflow run amos_wd06_closed_loop.yaml --ticks 270 --set controller.gait.selector.force=4
name: amos_wd06_closed_loop
doc: AMOS-WD06 in pybullet, closed through the neural controller (Steingrube et al. 2010).
dt: 0.037037037037037035          # = 9 / 243 s

blocks:
  robot:
    type: AMOSWD06
    params:
      world: flat                 # the main job sets the world (--world)
      time_step: 0.004115226337448559   # [D] 1/243 s physics step
      steps_per_tick: 9           # [D] physics steps per control tick: 27 Hz control
      solver_iterations: 20       # [D] pybullet numSolverIterations: 50 costs 40 % more time
                                  # for the same gaits; at 10 the controller's share of the
                                  # time passes 15 % (benchmarks/bench_closed_loop.py)
      noise: {FC1: 0.2, FC2: 0.2, FC3: 0.2, FC4: 0.2, FC5: 0.2, FC6: 0.2,   # [D] sensor noise
              LDR1: 1.0, LDR2: 1.0, IR1: 0.005, IR2: 0.005, IR3: 0.005,     # std in the channels'
              IR4: 0.005, IR7: 0.005, GR: 0.02, IM: 0.005, I: 0.05}         # units (N, lx, m, rad/s, rad, A)
      seed: 0                     # seed of the sensor noise (the main job's --seed)
      # [D] servo position gain 0.1 (about 40 ms time constant; the model's default 0.3 is
      # 14 ms): compliant legs share the load, and the tetrapod walks 40 % faster
      leg_servo: {force: 2.5, velocity: 6.5, kp: 0.1, kd: 1.0}
    inputs: {targets: targets.y}

  sensors:
    graph: sensor_interface.yaml
    inputs: {FC1: robot.FC1, FC2: robot.FC2, FC3: robot.FC3, FC4: robot.FC4, FC5: robot.FC5,
             FC6: robot.FC6, LDR1: robot.LDR1, LDR2: robot.LDR2, IR1: robot.IR1, IR2: robot.IR2,
             IR3: robot.IR3, IR4: robot.IR4, IR5: robot.IR5, IR6: robot.IR6, IR7: robot.IR7,
             GR: robot.GR, IM: robot.IM, I: robot.I, UD: robot.UD, AW: robot.AW}

  controller:
    graph: amos_wd06.yaml
    params:
      # the robot model's joint windows (robots/hexapod.py JOINT_WINDOWS), deg, commands −1 .. +1
      joints.tc_front: [-5.0, 35.0]    # [D] backward .. forward
      joints.tc_middle: [-20.0, 20.0]  # [D]
      joints.tc_hind: [-35.0, 5.0]     # [D]
      joints.ctr: [-25.0, 10.0]        # [D] down (stance) .. up (swing)
      # [D] FTi held at the neutral 10°. Six stiff legs on flat ground are statically
      # indeterminate: a few mm of foot height decide which legs carry the body. With the
      # model's full 0..20° (1 cm of foot height, out of step with CTr: the FTi neurons put the
      # foot lowest at lift-off) stance legs hovered half the time and the foot contacts read
      # 3 of 6 feet off on level floor ("rough terrain"); with a 10° window (AMOS II's width)
      # still 2.7. Held, a stance leg is on the ground 75-90 % of its stance
      # (`cpgflow experiment gaits`; the tuning is told in experiments/closed_loop.py)
      joints.fti: [10.0, 10.0]
      # [D] before the first command reaches a delayed leg (τ_L + 2τ = 126 ticks) its buffer
      # reads −1: leg down and back. With 0 the left legs hung half lifted for 3-5 s and the
      # feet-off detector chose "rough terrain" at the start
      motor.delay.initial: -1.0
    inputs: {FC1: sensors.FC1, FC2: sensors.FC2, FC3: sensors.FC3, FC4: sensors.FC4,
             FC5: sensors.FC5, FC6: sensors.FC6, LDR1: sensors.LDR1, LDR2: sensors.LDR2,
             IR1: sensors.IR1, IR2: sensors.IR2, IR3: sensors.IR3, IR4: sensors.IR4,
             IR5: sensors.IR5, IR6: sensors.IR6, IR7: sensors.IR7, GR: sensors.GR, IM: sensors.IM,
             I: sensors.I, UD: sensors.UD, AW: sensors.AW}

  targets:                        # the 18 leg targets and the backbone: the robot's 19 joints
    type: Concat
    params: {sizes: [18, null]}
    inputs: {in0: controller.q, in1: controller.BJ}

probes: [robot.FC1, robot.FC2, robot.FC3, robot.FC4, robot.FC5, robot.FC6, robot.LDR1, robot.LDR2,
         robot.IR1, robot.IR2, robot.IR3, robot.IR4, robot.IR5, robot.IR6, robot.IR7, robot.GR,
         robot.IM, robot.I, robot.UD, robot.AW, robot.pose, targets.y]

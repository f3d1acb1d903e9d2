# The closed loop of the paper (Fig. 1): the simulated AMOS-WD06 in its world, its sensors
# scaled to the controller's units, the neural controller, and its motor commands mapped onto
# the robot's joints. No UnitDelay is needed: the robot block has no direct feedthrough (its
# outputs at tick t are the readings after the physics of tick t − 1; the physics step is the
# loop's delay).
#
#   robot ─► sensors ─► controller ─► actuators ─┐
#     ▲                                           │
#     └───────────────────────────────────────────┘
#
# Rates: one tick is one control period of the robot (steps_per_tick physics steps of
# time_step s); the graph's dt is derived from the robot block: 1/27 s, the controller's tick
# (amos_wd06.yaml, [G]), so its time constants in ticks mean the seconds its files say.
#
#   cpgflow run                                   # the main job: this graph in the parcours
#   cpgflow run amos_wd06_closed_loop.yaml --ticks 270 --set controller.gait.selector.force=4
name: amos_wd06_closed_loop
doc: AMOS-WD06 in pybullet, closed through the neural controller (Steingrube et al. 2010).

blocks:
  robot:
    # World and noise seed: the main job's --world and --seed. The physics rates and solver
    # (9 steps of 1/243 s per tick, 20 solver iterations) and the compliant leg servos (position
    # gain 0.1) are the model's defaults [D], each with its measured reason, in robots/model.py
    # (Physics, HexapodParams.leg_servo).
    type: AMOSWD06
    params:
      noise: {FC1: 0.2, FC2: 0.2, FC3: 0.2, FC4: 0.2, FC5: 0.2, FC6: 0.2,   # [D] sensor noise
              LDR1: 1.0, LDR2: 1.0, IR1: 0.005, IR2: 0.005, IR3: 0.005,     # std in the channels'
              IR4: 0.005, IR7: 0.005, GR: 0.02, IM: 0.005, I: 0.05}         # units (N, lx, m, rad/s, rad, A)
    inputs: {targets: actuators.targets}

  sensors:
    graph: sensor_interface.yaml
    inputs: {"*": robot}          # the 20 sensor channels, by name

  controller:
    graph: amos_wd06.yaml
    params:
      # [D] before the first command reaches a delayed leg (τ_L + 2τ = 126 ticks) its buffer
      # reads −1: leg down and back. With 0 the left legs hung half lifted for 3-5 s and the
      # feet-off detector chose "rough terrain" at the start
      motor.delay.initial: -1.0
    inputs: {"*": sensors}        # the 20 sensor signals, by name

  actuators:
    graph: actuator_interface.yaml
    inputs: {m: controller.m}

probes: [robot.*, actuators.targets]

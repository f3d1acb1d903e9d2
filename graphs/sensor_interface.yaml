# The robot's 20 sensor channels in physical units (robots/channels.py) -> the normalised units
# the controller assumes (amos_wd06.yaml), so the controller stays robot-agnostic: swap this
# file, not the controller, for another robot. Every scale is a [D] value of this project (onto
# [0, 1]: SensorScale's default out_range).
#
#   FC1..FC6  N (normal force on the foot)  -> [0, 1], 1 = foot on the ground
#   LDR1/2    lx                            -> [0, 1] normalised intensity
#   IR1..IR7  m (0.8 m = nothing seen)      -> [0, 1] proximity over 0.5 m, 1 = touching
#   GR        rad/s (roll, pitch, yaw rate) -> rad/s tilt rate √(roll² + pitch²)
#   IM        rad (pitch, roll)             -> rad pitch, nose up +
#   I, AW, UD                               -> unchanged (A, 0..1, 0/1)
name: sensor_interface
doc: AMOS-WD06 sensors in physical units -> the controller's normalised sensor signals.

inputs:
  FC1: {unit: N, doc: "normal force on foot R1"}
  FC2: {unit: N, doc: "normal force on foot R2"}
  FC3: {unit: N, doc: "normal force on foot R3"}
  FC4: {unit: N, doc: "normal force on foot L1"}
  FC5: {unit: N, doc: "normal force on foot L2"}
  FC6: {unit: N, doc: "normal force on foot L3"}
  LDR1: {unit: lx, doc: "illuminance, front left"}
  LDR2: {unit: lx, doc: "illuminance, front right"}
  IR1: {unit: m, doc: "range, front left"}
  IR2: {unit: m, doc: "range, front right"}
  IR3: {unit: m, doc: "range, at the left front leg"}
  IR4: {unit: m, doc: "range, at the right front leg"}
  IR5: {unit: m, doc: "range, left middle leg (switched off)"}
  IR6: {unit: m, doc: "range, right middle leg (switched off)"}
  IR7: {unit: m, doc: "range, rear"}
  GR: {shape: [3], unit: rad/s, doc: "body rates: roll, pitch, yaw"}
  IM: {shape: [2], unit: rad, doc: "inclinometer: pitch (nose up +), roll (left up +)"}
  I: {unit: A, doc: "total motor current"}
  UD: {doc: "upside-down detector, 0/1"}
  AW: {doc: "auditory-wind detector, 0..1"}

outputs:
  FC1: fc1.y
  FC2: fc2.y
  FC3: fc3.y
  FC4: fc4.y
  FC5: fc5.y
  FC6: fc6.y
  LDR1: ldr1.y
  LDR2: ldr2.y
  IR1: ir1.y
  IR2: ir2.y
  IR3: ir3.y
  IR4: ir4.y
  IR5: ir5.y
  IR6: ir6.y
  IR7: ir7.y
  GR: tilt_rate.y
  IM: pitch.y
  I: inputs.I                    # already in the controller's units: A, 0/1, 0..1
  UD: inputs.UD
  AW: inputs.AW

blocks:
  # ---- foot contact: 0 N -> 0, 2 N and more -> 1. The 3.0 kg robot puts 4.9 N on each foot
  # standing and 6-10 N on a stance foot walking; a swinging foot reads 0 [D]
  fc1: {type: SensorScale, params: {in_range: [0.0, 2.0]}, inputs: {x: inputs.FC1}}
  fc2: {type: SensorScale, params: {in_range: [0.0, 2.0]}, inputs: {x: inputs.FC2}}
  fc3: {type: SensorScale, params: {in_range: [0.0, 2.0]}, inputs: {x: inputs.FC3}}
  fc4: {type: SensorScale, params: {in_range: [0.0, 2.0]}, inputs: {x: inputs.FC4}}
  fc5: {type: SensorScale, params: {in_range: [0.0, 2.0]}, inputs: {x: inputs.FC5}}
  fc6: {type: SensorScale, params: {in_range: [0.0, 2.0]}, inputs: {x: inputs.FC6}}

  # ---- light: 0 lx -> 0, 500 lx and more -> 1 [D]. A "normal" lamp (100 cd) gives 100 lx at
  # 1 m straight ahead (0.2) and 500 lx at 0.45 m; a "strong" one (1000 cd) 1.0 up to 1.4 m
  ldr1: {type: SensorScale, params: {in_range: [0.0, 500.0]}, inputs: {x: inputs.LDR1}}
  ldr2: {type: SensorScale, params: {in_range: [0.0, 500.0]}, inputs: {x: inputs.LDR2}}

  # ---- infra-red: proximity 1 − d/0.5 m [D]. Over the sensors' full 0.8 m the orienting turned
  # away from anything within 0.63 m, so the robot dithered in a 1.8 m wide corridor, and the rear
  # sensor took the ground behind for a predator at the foot of a slope; over 0.5 m the orienting
  # switches on at 0.39 m and the predator detector at 0.25 m
  ir1: {type: SensorScale, params: {in_range: [0.5, 0.0]}, inputs: {x: inputs.IR1}}
  ir2: {type: SensorScale, params: {in_range: [0.5, 0.0]}, inputs: {x: inputs.IR2}}
  ir3: {type: SensorScale, params: {in_range: [0.5, 0.0]}, inputs: {x: inputs.IR3}}
  ir4: {type: SensorScale, params: {in_range: [0.5, 0.0]}, inputs: {x: inputs.IR4}}
  ir5: {type: SensorScale, params: {in_range: [0.5, 0.0]}, inputs: {x: inputs.IR5}}
  ir6: {type: SensorScale, params: {in_range: [0.5, 0.0]}, inputs: {x: inputs.IR6}}
  ir7: {type: SensorScale, params: {in_range: [0.5, 0.0]}, inputs: {x: inputs.IR7}}

  # ---- body motion: the controller reads the tilt rate (yaw excluded, so turning on the spot
  # is not taken for rough ground) and the pitch
  tilt_rate: {type: Norm, params: {size: 3, indices: [0, 1]}, inputs: {x: inputs.GR}}
  pitch: {type: Pick, params: {size: 2, index: 0}, inputs: {x: inputs.IM}}

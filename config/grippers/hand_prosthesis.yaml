# Hand-prosthesis-sized gripper (two opposing "fingers" of a myoelectric hand, modelled as a
# parallel jaw). Opening and force follow the Ottobock SensorHand Speed datasheet (opening
# width 100 mm, grip force up to 100 N; we use 60 N, a firm everyday grip). The prosthesis
# fingers are broad and short compared with a robot gripper; widths and depths are estimates
# of an adult hand's thumb/finger pads.
name: hand_prosthesis
max_opening: 0.10
finger_width: 0.025
finger_depth: 0.04
finger_thickness: 0.018
palm_width: 0.14
palm_height: 0.08
palm_depth: 0.05
closing_force: 60.0
closing_speed: 0.1
finger_friction: 0.9

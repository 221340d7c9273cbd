# Hand-prosthesis-sized gripper (two opposing "fingers" of a myoelectric hand, modelled as a
# parallel jaw). Opening and force follow the Ottobock SensorHand Speed datasheet (opening
# width 100 mm, grip force up to 100 N; simulated value below). The prosthesis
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
# closing_force is the SIMULATED force per finger. The SensorHand itself grips with up to 100 N; in Bullet, light objects
# squeezed with tens of newtons are ejected by the contact solver (measured: centred top
# grasps on the 58 YCB objects alone succeed 29/58 at 10 N, 10/58 at 40 N). 10 N per finger
# with friction 0.6 holds about 1.2 kg, more than any object in our sets.
closing_force: 10.0     # [N] per finger, simulated
closing_speed: 0.1
finger_friction: 0.9

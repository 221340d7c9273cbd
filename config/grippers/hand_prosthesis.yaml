# Hand-prosthesis-sized gripper (two opposing "fingers" of a myoelectric hand, modelled as a
# parallel jaw). Source: Ottobock SensorHand Speed datasheet (opening width 100 mm, grip force
# up to 100 N, speed up to 300 mm/s at the fingertips). The fingers are broad and short
# compared with a robot gripper; widths and depths are estimates of an adult hand's
# thumb/finger pads.
name: hand_prosthesis
max_opening: 0.10       # [m] (datasheet)
finger_width: 0.025     # [m] (estimate)
finger_depth: 0.04      # [m] (estimate)
finger_thickness: 0.018 # [m] (estimate)
palm_width: 0.14        # [m]
palm_height: 0.08       # [m]
palm_depth: 0.05        # [m]
closing_force: 100.0    # [N] grip force (datasheet)
closing_speed: 0.15     # [m/s] per finger (half the fingertip closing speed)
finger_friction: 0.9    # silicone glove (estimate)
finger_mass: 0.05       # [kg] per finger (estimate)

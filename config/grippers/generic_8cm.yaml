# Generic parallel-jaw gripper with an 8 cm stroke, modelled on the Franka Emika Panda hand.
# Sources: Franka Emika Panda datasheet (hand: travel 80 mm, continuous grasp force 70 N,
# maximum 140 N, hand mass about 0.73 kg); pad size from the fingertip pad collision boxes of
# the Panda model in MuJoCo Menagerie (17 mm wide pads). Finger depth, finger thickness and
# palm size are estimates of the stock fingers and housing, rounded to whole millimetres.
name: generic_8cm
max_opening: 0.08       # [m] inner pad distance, fully open (datasheet travel)
finger_width: 0.018     # [m] pad width, perpendicular to closing and approach (17 mm pads)
finger_depth: 0.045     # [m] usable finger length along the approach (estimate)
finger_thickness: 0.01  # [m] along the closing axis (estimate)
palm_width: 0.12        # [m] along the closing axis (>= max_opening + 2 finger_thickness)
palm_height: 0.05       # [m]
palm_depth: 0.04        # [m] along the approach
closing_force: 70.0     # [N] grasp force, each pad presses this hard (datasheet: 70 N continuous)
closing_speed: 0.05     # [m/s] per finger (estimate of a typical commanded speed)
finger_friction: 1.0    # rubber-coated pads (estimate; no datasheet value)
finger_mass: 0.015      # [kg] per finger (Menagerie Panda finger inertial)

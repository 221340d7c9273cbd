# Generic parallel-jaw gripper with an 8 cm stroke.
# Stroke and force follow the Franka Emika Panda hand datasheet (travel 80 mm, continuous
# force 70 N; see closing_force below for the simulated value). Finger and palm sizes are
# estimates of that hand's stock fingers and housing, rounded to whole millimetres.
name: generic_8cm
max_opening: 0.08       # [m] inner pad distance, fully open
finger_width: 0.02      # [m] pad width, perpendicular to closing and approach
finger_depth: 0.045     # [m] usable finger length along the approach
finger_thickness: 0.01  # [m] along the closing axis
palm_width: 0.12        # [m] along the closing axis (>= max_opening + 2 finger_thickness)
palm_height: 0.05       # [m]
palm_depth: 0.04        # [m] along the approach
# closing_force is the SIMULATED force per finger. The Franka hand itself holds 70 N continuous; in Bullet, light objects
# squeezed with tens of newtons are ejected by the contact solver (measured: centred top
# grasps on the 58 YCB objects alone succeed 29/58 at 10 N, 10/58 at 40 N). 10 N per finger
# with friction 0.6 holds about 1.2 kg, more than any object in our sets.
closing_force: 10.0     # [N] per finger, simulated
closing_speed: 0.1      # [m/s] per finger
finger_friction: 1.0    # rubber pads

# PR2 parallel gripper (Willow Garage).
# Sources: the PR2 specification sheet (Willow Garage) lists a 0-90 mm gripper opening and an
# 80 N grip force (values as recalled, not re-checked against the sheet here); pr2_description limits the gripper joint to a 0.09 m gap; the gripper action takes a
# max_effort in newtons (pr2_controllers_msgs/Pr2GripperCommand). Finger pad size and palm
# are estimates from the PR2 gripper meshes (about 2 cm wide pads, 4 cm deep fingers).
name: pr2
max_opening: 0.09       # [m]
finger_width: 0.02      # [m] (estimate)
finger_depth: 0.04      # [m] (estimate)
finger_thickness: 0.012 # [m] (estimate)
palm_width: 0.12        # [m]
palm_height: 0.06       # [m]
palm_depth: 0.05        # [m]
closing_force: 80.0     # [N] grasp force (spec sheet)
closing_speed: 0.04     # [m/s] per finger (estimate)
finger_friction: 1.0    # rubber fingertip pads (estimate)
finger_mass: 0.05       # [kg] per finger (estimate)

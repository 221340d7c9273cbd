# PR2 parallel gripper (Willow Garage).
# max_opening: the PR2 gripper gap is about 0-90 mm (pr2_description's gripper joint is
# limited to a gap of 0.09 m). closing_force: the gripper action is commanded with a
# max_effort in newtons (pr2_controllers_msgs/Pr2GripperCommand); 50 N is a value commonly
# used for household objects, below the hardware limit. Finger pad size and palm are
# estimates from the PR2 gripper meshes (about 2 cm wide pads, 4 cm deep fingers); treat
# them as approximate.
name: pr2
max_opening: 0.09
finger_width: 0.02
finger_depth: 0.04
finger_thickness: 0.012
palm_width: 0.12
palm_height: 0.06
palm_depth: 0.05
closing_force: 50.0
closing_speed: 0.08
finger_friction: 1.0

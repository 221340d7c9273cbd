# PR2 parallel gripper (Willow Garage).
# max_opening: the PR2 gripper gap is about 0-90 mm (pr2_description's gripper joint is
# limited to a gap of 0.09 m). closing_force: the gripper action is commanded with a
# max_effort in newtons (pr2_controllers_msgs/Pr2GripperCommand), commonly around 50 N
# for household objects (simulated value below). Finger pad size and palm are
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
# closing_force is the SIMULATED force per finger. The PR2 hand itself can squeeze much harder; in Bullet, light objects
# squeezed with tens of newtons are ejected by the contact solver (measured: centred top
# grasps on the 58 YCB objects alone succeed 29/58 at 10 N, 10/58 at 40 N). 10 N per finger
# with friction 0.6 holds about 1.2 kg, more than any object in our sets.
closing_force: 10.0     # [N] per finger, simulated
closing_speed: 0.08
finger_friction: 1.0

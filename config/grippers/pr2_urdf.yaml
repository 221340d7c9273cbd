# The PR2 hand of config/robots/pr2/robot.urdf as a judge gripper (sim_world, clear_table.launch):
# the same collision boxes the approach planner uses, so that the physics judge executes the hand
# the planner placed. Finger: box 0.02 x 0.01 x 0.075 (width x thickness x length); palm: box
# 0.05 x 0.11 x 0.08 (height x width along the closing axis x depth). Force and speed as pr2.yaml
# (PR2 specification sheet: 80 N).
name: pr2_urdf
max_opening: 0.09       # [m] robot.yaml max_opening_width
finger_width: 0.02      # [m] URDF finger box
finger_depth: 0.075     # [m] URDF finger box length
finger_thickness: 0.01  # [m] URDF finger box
palm_width: 0.11        # [m] URDF palm box
palm_height: 0.05       # [m] URDF palm box
palm_depth: 0.08        # [m] URDF palm box
closing_force: 80.0     # [N] (pr2.yaml)
closing_speed: 0.04     # [m/s] (pr2.yaml)
finger_friction: 1.0    # (pr2.yaml)
finger_mass: 0.05       # [kg] (pr2.yaml)

# The KUKA LWR's two-finger Michelangelo-hand approximation of config/robots/kuka_lwr/robot.urdf
# as a judge gripper (sim_world, clear_table.launch): the planner's collision boxes. Finger: box
# 0.03 x 0.02 x 0.08; palm: box 0.06 x 0.14 x 0.09. Force and speed as hand_prosthesis.yaml (the
# Michelangelo hand is an Ottobock prosthesis of the same class; its own force not checked here).
name: kuka_lwr_urdf
max_opening: 0.10       # [m] robot.yaml max_opening_width
finger_width: 0.03      # [m] URDF finger box
finger_depth: 0.08      # [m] URDF finger box length
finger_thickness: 0.02  # [m] URDF finger box
palm_width: 0.14        # [m] URDF palm box
palm_height: 0.06       # [m] URDF palm box
palm_depth: 0.09        # [m] URDF palm box
closing_force: 100.0    # [N] (hand_prosthesis.yaml)
closing_speed: 0.15     # [m/s] (hand_prosthesis.yaml)
finger_friction: 0.9    # (hand_prosthesis.yaml)
finger_mass: 0.05       # [kg] (hand_prosthesis.yaml)

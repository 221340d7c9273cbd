# The Schunk LWA's SensorHand-sized parallel gripper of config/robots/schunk_lwa/robot.urdf as a
# judge gripper (sim_world, clear_table.launch): the planner's collision boxes. Finger: box
# 0.025 x 0.015 x 0.07; palm: box 0.05 x 0.13 x 0.07. Force and speed as hand_prosthesis.yaml
# (Ottobock SensorHand Speed datasheet: up to 100 N).
name: schunk_lwa_urdf
max_opening: 0.10        # [m] robot.yaml max_opening_width
finger_width: 0.025      # [m] URDF finger box
finger_depth: 0.07       # [m] URDF finger box length
finger_thickness: 0.015  # [m] URDF finger box
palm_width: 0.13         # [m] URDF palm box
palm_height: 0.05        # [m] URDF palm box
palm_depth: 0.07         # [m] URDF palm box
closing_force: 100.0     # [N] (hand_prosthesis.yaml)
closing_speed: 0.15      # [m/s] (hand_prosthesis.yaml)
finger_friction: 0.9     # (hand_prosthesis.yaml)
finger_mass: 0.05        # [kg] (hand_prosthesis.yaml)

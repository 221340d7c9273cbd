# One parallel-jaw grasp found by the HAF detector.
# Every pose, point and vector below is expressed in pose.header.frame_id: the grasp frame of the
# goal (its z axis is the table normal, pointing up), or the cloud's own frame when the goal set
# fit_table. Lengths in metres, angles in radians (see doc/conventions.md).

# Quality: floor(score) is the paper's eq. 5 value (69 = fully graspable neighbourhood); the
# fraction in [0.5, 1) is a tie-break (run length of equal maxima, then SVM margin). Higher is better.
float32 score

# Gripper tool-centre pose. position = center. Orientation: the pose's x axis is the closing axis
# (fingers move along +/-x), its z axis is -approach (the gripper moves along -z of the pose, i.e.
# down onto the object for a top grasp), y = z cross x.
geometry_msgs/PoseStamped pose

# [m] tool centre point: on the top surface of the object, midway between the fingers.
geometry_msgs/Point center

# [m] open fingertip positions: center -/+ closing * opening_width / 2.
geometry_msgs/Point[2] finger_points

# Unit vector: the direction in which the gripper moves toward the object ((0, 0, -1) = top grasp).
geometry_msgs/Vector3 approach

# Unit vector, perpendicular to approach: the axis along which the fingers close.
geometry_msgs/Vector3 closing

# [rad] rotation of the closing axis about the table normal, in [0, 2*pi) (search parameter).
float32 roll

# [rad] angle between approach and the downward table normal, >= 0 (0 = top grasp).
float32 tilt

# [m] pre-grasp opening of the gripper: width_fraction * max_opening_width.
float32 opening_width

# Pre-grasp opening as a fraction of the fully open gripper, in (0, 1] (paper section 6).
float32 width_fraction

# Parameters of the grasp_server node (private namespace). Units: metres, seconds.
# These are also the node's built-in defaults: `rosrun haf_grasp grasp_server` without this file
# runs on exactly these values (and logs which ones it took by default).
# Change at run time (all but cloud_topic): dynamic_reconfigure (cfg/GraspServer.cfg),
#   rosrun dynamic_reconfigure dynparam set /grasp_server max_grasps 3
# or `rosparam set /grasp_server/<name> <value>` then `rosservice call /grasp_server/reload_parameters`.
# Invalid values are refused; a change during a goal applies from the next goal.

# Default grasp frame: z axis = table normal (up), table top at z = 0. Goals with an empty
# grasp_frame use it; clouds in other frames are transformed into it with tf2.
base_frame: base_link
# [s] longest wait for the transform cloud frame -> grasp frame (then the goal aborts, TF_ERROR).
tf_timeout: 0.5
# Model folder (features.txt and model.trees, boosted trees; or features.txt, range.txt and
# model.svm, an SVM such as the package's data/model/svm); "" = the package's data/model (trees).
model_dir: ""

# Defaults for goals that leave the field zero/empty (and for topic / PCD requests).
profile: top                # top: 12 rolls, tilt 0; full: tilts 0/20/40 deg x widths 1, 1/2, 1/3
max_grasps: 10              # grasps returned, best first
search_size_x: 0.0          # [m] search area along the grasp frame x; 0 = automatic
search_size_y: 0.0          # [m] along y; 0 = automatic
max_auto_search_size: 0.60  # [m] cap of each side of the automatic search area
min_center_height: 0.02     # [m] grasp centres lower than this above the table are not tested, except
flat_object_height: 0.01    # [m] flat objects: centres down to this, 1 cm above their window's lowest cell
center_max_shift: 0.02      # [m] grasps move up to this along their closing axis to the middle of the top face between the fingers; 0 = off
center_drop: 0.005          # [m] grasp centring: points this far below the grasp centre are not its object
min_finger_reach: 0.03      # [m] grasps whose open fingers land on something less than this below the grasp centre (or above the table, if nearer) are left out; 0 = off
max_moment: 2.5e-5         # [m^4] grasps holding the surface connected to them with a larger volume moment about the closing line are left out (the object would turn out of the fingers); 0 = off
max_tilt_fraction: 0.5     # grasps whose connected surface is centred farther than this fraction of their opening (max_opening_width, narrowed ones less) from them along the closing axis are left out (it reaches around a finger and tips: a plate or a bowl by its rim); 0.5 = at the finger; 0 = off
search_score_offset: -20.0  # profile full: added, for the ranking only, to the scores of tilted or narrowed grasps (the judge holds vertical, fully open ones far more often); 0 = one ranking of the raw scores
sensor_at_cloud_origin: false  # true for clouds in a camera frame: its origin is the sensor, and grasps whose finger zones it does not see into are left out
max_opening_width: 0.10     # [m] fully open gripper (the model was trained for 0.10)
threads: 0                  # detector worker threads; 0 = all cores
use_prefilter: true         # classify through the model's first stage (prefilter.svm) when it has one

max_time: 10.0              # [s] time budget of goals with max_time 0; best-so-far after it
quality_threshold: 0.0      # goals with quality_threshold 0 stop at this score (0: search everything)

# Topic and PCD-path inputs.
cloud_topic: ""             # "" = off; else detect on every cloud on this topic (queue 1)
cloud_fit_table: false      # topic / PCD input: estimate the table plane instead of using tf
pcd_frame: ""               # frame of clouds read via ~pcd_path; "" = base_frame

# rviz markers on ~markers (only computed while someone subscribes).
publish_markers: true
marker_grippers: 5               # gripper markers drawn, best in red
marker_bar_height_per_unit: 0.001  # [m] evaluation-bar length per unit of eq. 5 value (69 = max)

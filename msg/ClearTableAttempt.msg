# One attempt of the clear_table task (haf_grasp/ClearTable). Units: metres, seconds.
uint8 OUTCOME_SUCCESS=0             # lifted; the gripper still holds it after the lift
uint8 OUTCOME_NO_GRASP=1            # calc_grasps found nothing (ends the task)
uint8 OUTCOME_NO_PLAN=2             # plan_grasp reached none of the grasps (IK, path, approach)
uint8 OUTCOME_APPROACH_COLLISION=3  # the hand hit something on the final approach
uint8 OUTCOME_EMPTY=4               # the gripper closed on nothing
uint8 OUTCOME_SLIPPED=5             # held after closing, lost in the lift
uint8 OUTCOME_EXECUTION_ERROR=6     # the driver refused or failed a trajectory
int32 index
uint8 outcome
string outcome_name
string message
# Grasps detected, and the grasp planned (table frame; empty frame_id when none was planned).
uint32 grasps_detected
haf_grasp/Grasp grasp
# plan_grasp's status (haf_grasp/PlanGrasp result constants); 255 = not planned.
uint8 plan_status
# [m] gripper width reading after closing and after the lift.
float32 width_closed
float32 width_lifted
# Wall time of the stages: capture + calc_grasps, plan_grasp, trajectories + gripper.
float32 detection_time
float32 planning_time
float32 execution_time
# Objects on the table after the attempt (ground truth of the simulation; -1 = unknown).
int32 objects_left

<!-- The sim_world node: a simulated table (scene, depth cameras on ~camera<i>/points, tf
     table -> camera, object markers, physics-judged grasps through ~execute_grasp).
       roslaunch haf_grasp sim_world.launch scene:=basket count:=5 cameras:=2 -->
<launch>
  <arg name="scene" default="pile" doc="single, pile, packed, basket or stacked"/>
  <arg name="objects" default="procedural" doc="procedural[:kinds] or an object folder (meshes + masses.tsv)"/>
  <arg name="count" default="3" doc="objects to place (0 = an empty table)"/>
  <arg name="seed" default="0" doc="scene seed"/>
  <arg name="scene_file" default="" doc="a scene JSON (haf_sim) instead of generating"/>
  <arg name="cameras" default="1" doc="1 or 2 depth cameras"/>
  <arg name="camera_setup" default="head" doc="head (robot head) or side (clutter benchmark view)"/>
  <arg name="gripper" default="generic_8cm" doc="the judge's gripper (config/grippers/GRIPPER.yaml or a path)"/>
  <arg name="table_frame" default="table" doc="the world frame: z up, table top at z = 0"/>
  <arg name="robot" default="" doc="publish tf table -> this robot's base link (empty: robot_driver does)"/>
  <node pkg="haf_grasp" type="sim_world" name="sim_world" output="screen" required="true">
    <param name="scene" value="$(arg scene)"/>
    <param name="objects" value="$(arg objects)"/>
    <param name="count" value="$(arg count)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="scene_file" value="$(arg scene_file)"/>
    <param name="cameras" value="$(arg cameras)"/>
    <param name="camera_setup" value="$(arg camera_setup)"/>
    <param name="gripper" value="$(arg gripper)"/>
    <param name="table_frame" value="$(arg table_frame)"/>
    <param name="robot" value="$(arg robot)"/>
  </node>
</launch>

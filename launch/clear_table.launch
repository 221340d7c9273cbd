<!-- The clear-table task on a simulated world: sim_world, grasp_server, approach_planner,
     robot_driver (world backend: its gripper acts in sim_world), robot_state_publisher and
     clear_table; run:=true sends one task goal (scripts/clear_table_client.py) and prints its result.
       roslaunch haf_grasp clear_table.launch robot:=pr2 scene:=pile objects:=procedural rviz:=true
       roslaunch haf_grasp clear_table.launch robot:=kuka_lwr scene:=basket mode:=basket count:=5 -->
<launch>
  <arg name="robot" default="schunk_lwa" doc="schunk_lwa, pr2 or kuka_lwr"/>
  <arg name="scene" default="pile" doc="sim_world scene: single, pile, packed, basket, stacked"/>
  <arg name="objects" default="procedural" doc="procedural[:kinds] or an object folder"/>
  <arg name="count" default="3" doc="objects in the scene (0 = an empty table)"/>
  <arg name="seed" default="0" doc="scene seed"/>
  <arg name="cameras" default="1" doc="sim_world cameras (1 or 2)"/>
  <arg name="mode" default="table" doc="task mode: table or basket"/>
  <arg name="time_scale" default="1.0" doc="trajectories run this many times faster than real time"/>
  <!-- The judge's hand: the robot's URDF hand (config/grippers/ROBOT_urdf.yaml: the planner's
       collision boxes), so that physics executes the hand the planner placed. -->
  <arg name="gripper" default="$(arg robot)_urdf" doc="the judge's gripper (config/grippers)"/>
  <arg name="run" default="true" doc="send one clear_table goal and print the result"/>
  <arg name="rviz" default="false" doc="start rviz (config/clear_table.rviz)"/>
  <arg name="plan_time" default="10.0" doc="[s] planning budget per attempt"/>
  <arg name="table_frame" default="table"/>
  <arg name="sensor_at_cloud_origin" default="false"
       doc="the simulated cameras publish in their optical frames: true = the detector checks that finger zones are seen (README, Seen finger zones)"/>

  <include file="$(find haf_grasp)/launch/sim_world.launch">
    <arg name="scene" value="$(arg scene)"/>
    <arg name="objects" value="$(arg objects)"/>
    <arg name="count" value="$(arg count)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="cameras" value="$(arg cameras)"/>
    <arg name="gripper" value="$(arg gripper)"/>
    <arg name="table_frame" value="$(arg table_frame)"/>
  </include>
  <include file="$(find haf_grasp)/launch/grasp_server.launch">
    <arg name="base_frame" value="$(arg table_frame)"/>
  </include>
  <param name="grasp_server/sensor_at_cloud_origin" value="$(arg sensor_at_cloud_origin)"/>
  <include file="$(find haf_grasp)/launch/approach_planner.launch">
    <arg name="robot" value="$(arg robot)"/>
    <arg name="table_frame" value="$(arg table_frame)"/>
    <arg name="max_time" value="$(arg plan_time)"/>
  </include>
  <param name="robot_description" textfile="$(find haf_grasp)/config/robots/$(arg robot)/robot.urdf"/>
  <node pkg="haf_grasp" type="robot_driver" name="robot_driver" output="screen" required="true">
    <param name="robot" value="$(arg robot)"/>
    <param name="backend" value="world"/>
    <param name="time_scale" value="$(arg time_scale)"/>
    <param name="world_service" value="sim_world/execute_grasp"/>
    <param name="table_frame" value="$(arg table_frame)"/>
  </node>
  <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher" output="log"/>
  <node pkg="haf_grasp" type="clear_table" name="clear_table" output="screen" required="true">
    <param name="robot" value="$(arg robot)"/>
    <param name="table_frame" value="$(arg table_frame)"/>
    <param name="plan_time" value="$(arg plan_time)"/>
  </node>
  <node if="$(arg run)" pkg="haf_grasp" type="clear_table_client.py" name="clear_table_client" output="screen">
    <param name="mode" value="$(arg mode)"/>
    <param name="robot" value="$(arg robot)"/>
  </node>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find haf_grasp)/config/clear_table.rviz" output="log"/>
</launch>

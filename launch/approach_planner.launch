<!-- The approach_planner node (action plan_grasp). -->
<launch>
  <arg name="robot" default="schunk_lwa" doc="default robot of goals (config/robots/ROBOT)"/>
  <arg name="table_frame" default="table" doc="planning frame: z = table normal, table top at z = 0"/>
  <arg name="max_time" default="10.0" doc="[s] default planning budget of a goal"/>
  <node pkg="haf_grasp" type="approach_planner" name="approach_planner" output="screen" required="true">
    <param name="robot" value="$(arg robot)"/>
    <param name="table_frame" value="$(arg table_frame)"/>
    <param name="max_time" value="$(arg max_time)"/>
  </node>
</launch>

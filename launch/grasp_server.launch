<!-- The grasp_server node with config/haf_grasp.yaml. -->
<launch>
  <arg name="config" default="$(find haf_grasp)/config/haf_grasp.yaml" doc="parameter file"/>
  <arg name="base_frame" default="base_link" doc="default grasp frame (z = table normal)"/>
  <arg name="cloud_topic" default="" doc="cloud topic to detect on continuously; empty = off"/>
  <node pkg="haf_grasp" type="grasp_server" name="grasp_server" output="screen" required="true">
    <rosparam command="load" file="$(arg config)"/>
    <param name="base_frame" value="$(arg base_frame)"/>
    <param name="cloud_topic" value="$(arg cloud_topic)"/>
  </node>
</launch>

<!-- Demo: grasp_server + grasp_client on a PCD (default: the bundled synthetic scene, whose
     points are in a table frame: z up, table at z = 0). The client prints the JSON result. -->
<launch>
  <arg name="pcd" default="$(find haf_grasp)/data/demo/synthetic_scene.pcd" doc="cloud to detect on"/>
  <arg name="frame" default="base_link" doc="frame of the PCD's points (= grasp frame here)"/>
  <arg name="profile" default="top" doc="top or full"/>
  <arg name="rviz" default="false" doc="also start rviz with config/haf_grasp.rviz"/>
  <include file="$(find haf_grasp)/launch/grasp_server.launch">
    <arg name="base_frame" value="$(arg frame)"/>
  </include>
  <node pkg="haf_grasp" type="grasp_client" name="grasp_client" output="screen" required="true">
    <param name="pcd" value="$(arg pcd)"/>
    <param name="frame_id" value="$(arg frame)"/>
    <param name="profile" value="$(arg profile)"/>
    <param name="max_time" value="20.0"/>
    <param name="keep_alive" value="$(arg rviz)"/>
  </node>
  <include if="$(arg rviz)" file="$(find haf_grasp)/launch/rviz.launch"/>
</launch>

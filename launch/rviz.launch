<!-- rviz with the grasp markers (config/haf_grasp.rviz). -->
<launch>
  <arg name="config" default="$(find haf_grasp)/config/haf_grasp.rviz" doc="rviz display config"/>
  <node pkg="rviz" type="rviz" name="rviz" args="-d $(arg config)" output="log"/>
</launch>

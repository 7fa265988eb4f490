<launch>
  <!-- Live from ROS drivers: your INS, pod and detector publish InsSolution, PodState
       and DetectionArray (or, with standard_inputs:=true, NavSatFix + Imu and
       JointState); results on /seageo/geolocations, /seageo/targets/ID/fix,
       /seageo/tracks, /seageo/markers, TF earth → … → pod_camera_optical, /diagnostics.
       Every arg of geolocation.launch is accepted too (passed through). -->
  <arg name="ins_topic" default="/ins" doc="InsSolution input"/>
  <arg name="pod_topic" default="/pod" doc="PodState input"/>
  <arg name="detections_topic" default="/detections" doc="DetectionArray input"/>
  <arg name="rviz" default="false" doc="start rviz with rviz/seageo.rviz"/>

  <include file="$(dirname)/geolocation.launch" pass_all_args="true"/>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(dirname)/../rviz/seageo.rviz"/>
</launch>

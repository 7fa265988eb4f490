<launch>
  <!-- Live from ROS drivers: your INS, pod and detector publish InsSolution, PodState
       and DetectionArray; results on /seageo/geolocations, /seageo/targets/ID/fix,
       /seageo/markers, TF earth → … → pod_camera_optical, /diagnostics. -->
  <arg name="config_files" default="$(find sea_target_geolocation)/config/default.yaml"
       doc="comma-separated YAML files (configuration, then the calibrate output)"/>
  <arg name="ins_topic" default="/ins" doc="InsSolution input"/>
  <arg name="pod_topic" default="/pod" doc="PodState input"/>
  <arg name="detections_topic" default="/detections" doc="DetectionArray input"/>
  <arg name="use_filter" default="false" doc="adaptive line-of-sight filter"/>
  <arg name="standalone" default="false" doc="plain nodes instead of nodelets"/>
  <arg name="datum" default="first_fix" doc="'lat lon height' of map, or first_fix (kept while this launch lasts)"/>
  <arg name="every_frame" default="true" doc="the detector sends every image, also empty ones (skipped frame numbers are warned)"/>
  <arg name="tracking" default="true" doc="per-target tracks (the Tracker: tracks, tracks/ID/fix, track_markers)"/>
  <arg name="wait_s" default="0.5" doc="longest wait of a detection for its INS/pod (s)"/>
  <arg name="stale_s" default="1.0" doc="diagnostics: stream stale after this silence (s)"/>
  <arg name="image_topic" default="none" doc="camera images to draw the results on (image_overlay), or none"/>
  <arg name="rviz" default="false" doc="start rviz with rviz/seageo.rviz"/>

  <include file="$(dirname)/geolocation.launch">
    <arg name="config_files" value="$(arg config_files)"/>
    <arg name="ins_topic" value="$(arg ins_topic)"/>
    <arg name="pod_topic" value="$(arg pod_topic)"/>
    <arg name="detections_topic" value="$(arg detections_topic)"/>
    <arg name="use_filter" value="$(arg use_filter)"/>
    <arg name="standalone" value="$(arg standalone)"/>
    <arg name="datum" value="$(arg datum)"/>
    <arg name="every_frame" value="$(arg every_frame)"/>
    <arg name="tracking" value="$(arg tracking)"/>
    <arg name="wait_s" value="$(arg wait_s)"/>
    <arg name="stale_s" value="$(arg stale_s)"/>
    <arg name="image_topic" value="$(arg image_topic)"/>
  </include>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(dirname)/../rviz/seageo.rviz"/>
</launch>

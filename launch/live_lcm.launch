<launch>
  <!-- Live from LCM: the LcmBridge (in the same manager, so its messages reach the
       Geolocator without a copy) turns channels INS, POD, DETECTIONS into ROS. -->
  <arg name="lcm_url" default="" doc="LCM URL; empty: LCM's default udpm://239.255.76.67:7667?ttl=0"/>
  <arg name="ins_channel" default="INS" doc="LCM channel of ins_t"/>
  <arg name="pod_channel" default="POD" doc="LCM channel of pod_t"/>
  <arg name="detections_channel" default="DETECTIONS" doc="LCM channel of detections_t"/>
  <arg name="config_files" default="$(find sea_target_geolocation)/config/default.yaml"
       doc="comma-separated YAML files (configuration, then the calibrate output)"/>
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
    <arg name="use_filter" value="$(arg use_filter)"/>
    <arg name="standalone" value="$(arg standalone)"/>
    <arg name="datum" value="$(arg datum)"/>
    <arg name="every_frame" value="$(arg every_frame)"/>
    <arg name="tracking" value="$(arg tracking)"/>
    <arg name="wait_s" value="$(arg wait_s)"/>
    <arg name="stale_s" value="$(arg stale_s)"/>
    <arg name="image_topic" value="$(arg image_topic)"/>
  </include>
  <group ns="seageo">
    <node pkg="$(eval 'sea_target_geolocation' if arg('standalone') else 'nodelet')"
          type="$(eval 'lcm_bridge_node' if arg('standalone') else 'nodelet')" name="lcm_bridge"
          args="$(eval '' if arg('standalone') else 'load sea_target_geolocation/LcmBridge seageo_manager')"
          output="screen">
      <param name="lcm_url" value="$(arg lcm_url)"/>
      <param name="ins_channel" value="$(arg ins_channel)"/>
      <param name="pod_channel" value="$(arg pod_channel)"/>
      <param name="detections_channel" value="$(arg detections_channel)"/>
      <param name="stale_s" value="$(arg stale_s)"/>
    </node>
  </group>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(dirname)/../rviz/seageo.rviz"/>
</launch>

<launch>
  <!-- Replay a recording: a bag from `seageo simulate` or `seageo convert` (topics
       /ins, /pod, /detections) → the geolocation graph → rviz. -->
  <arg name="bag" doc="bag file to play"/>
  <arg name="rate" default="1.0" doc="playback speed factor"/>
  <arg name="delay" default="2.0" doc="seconds before playback starts (lets subscribers connect)"/>
  <arg name="config_files" default="$(find sea_target_geolocation)/config/default.yaml"
       doc="comma-separated YAML files; for a simulated flight, its config.yaml"/>
  <arg name="use_filter" default="false" doc="adaptive line-of-sight filter"/>
  <arg name="standalone" default="false" doc="plain nodes instead of nodelets"/>
  <arg name="datum" default="first_fix" doc="'lat lon height' of map, or first_fix (kept while this launch lasts)"/>
  <arg name="every_frame" default="false" doc="the recording holds every image, also empty ones (skipped frame numbers are warned); recordings by seageo simulate/convert hold none without detections"/>
  <arg name="tracking" default="true" doc="per-target tracks (the Tracker: tracks, tracks/ID/fix, track_markers)"/>
  <arg name="wait_s" default="0.5" doc="longest wait of a detection for its INS/pod (s)"/>
  <arg name="stale_s" default="1.0" doc="diagnostics: stream stale after this silence (s)"/>
  <arg name="image_topic" default="none" doc="camera images to draw the results on (image_overlay), or none"/>
  <arg name="rviz" default="true" doc="start rviz with rviz/seageo.rviz"/>
  <arg name="player_required" default="false" doc="end the launch when the bag ends"/>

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
  <node pkg="rosbag" type="play" name="player" required="$(arg player_required)" output="screen"
        args="--quiet --rate=$(arg rate) --delay=$(arg delay) $(arg bag)">
    <remap from="/ins" to="/seageo/ins"/>
    <remap from="/pod" to="/seageo/pod"/>
    <remap from="/detections" to="/seageo/detections"/>
  </node>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(dirname)/../rviz/seageo.rviz"/>
</launch>

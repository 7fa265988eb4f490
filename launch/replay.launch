<launch>
  <!-- Replay a recording: a bag from `seageo simulate` or `seageo convert` (topics
       /ins, /pod, /detections) → the geolocation graph → rviz. The player publishes
       /clock and use_sim_time is set, so that outside tools (tf2_tools echo.py, rviz,
       your own nodes) look TF up on the recording's time. Every arg of
       geolocation.launch is accepted too (passed through). -->
  <arg name="bag" doc="bag file to play"/>
  <arg name="rate" default="1.0" doc="playback speed factor"/>
  <arg name="delay" default="2.0" doc="seconds before playback starts (lets subscribers connect)"/>
  <arg name="ns" default="seageo" doc="namespace of every topic and node"/>
  <arg name="every_frame" default="false" doc="the recording holds every image, also empty ones (skipped frame numbers are warned); recordings by seageo simulate/convert hold none without detections"/>
  <arg name="use_sim_time" default="true" doc="ROS time from the player's /clock (the recording's time)"/>
  <arg name="rviz" default="true" doc="start rviz with rviz/seageo.rviz"/>
  <arg name="player_required" default="false" doc="end the launch when the bag ends"/>
  <arg name="loop" default="false" doc="play the bag again and again (each loop takes ROS time back: the jobs reset their histories)"/>

  <param name="/use_sim_time" value="$(arg use_sim_time)"/>
  <arg name="_clock" value="$(eval '--clock' if arg('use_sim_time') else '')"/>
  <arg name="_loop" value="$(eval '--loop' if arg('loop') else '')"/>
  <include file="$(dirname)/geolocation.launch" pass_all_args="true"/>
  <node pkg="rosbag" type="play" name="player" required="$(arg player_required)" output="screen"
        args="--quiet $(arg _clock) $(arg _loop) --rate=$(arg rate) --delay=$(arg delay) $(arg bag)">
    <remap from="/ins" to="/$(arg ns)/ins"/>
    <remap from="/pod" to="/$(arg ns)/pod"/>
    <remap from="/detections" to="/$(arg ns)/detections"/>
  </node>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(dirname)/../rviz/seageo.rviz"/>
</launch>

<launch>
  <!-- Live from LCM: the LcmBridge (in the same manager, so its messages reach the
       Geolocator without a copy) turns channels INS, POD, DETECTIONS into ROS. Every
       arg of geolocation.launch is accepted too (passed through). -->
  <arg name="lcm_url" default="" doc="LCM URL; empty: LCM's default udpm://239.255.76.67:7667?ttl=0"/>
  <arg name="ins_channel" default="INS" doc="LCM channel of ins_t"/>
  <arg name="pod_channel" default="POD" doc="LCM channel of pod_t"/>
  <arg name="detections_channel" default="DETECTIONS" doc="LCM channel of detections_t"/>
  <arg name="ns" default="seageo" doc="namespace of every topic and node"/>
  <arg name="manager" default="seageo_manager" doc="nodelet manager (in ns)"/>
  <arg name="standalone" default="false" doc="plain nodes instead of nodelets"/>
  <arg name="respawn" default="true" doc="start a job that dies again (nodelet mode: the manager, its nodelets reloaded); false: every job required, one that dies ends the launch"/>
  <arg name="stale_s" default="1.0" doc="diagnostics: stream stale after this silence (s)"/>
  <arg name="rviz" default="false" doc="start rviz with rviz/seageo.rviz"/>

  <include file="$(dirname)/geolocation.launch" pass_all_args="true"/>
  <group ns="$(arg ns)">
    <node pkg="sea_target_geolocation"
          type="$(eval 'lcm_bridge_node' if arg('standalone') else 'nodelet_loader')" name="lcm_bridge"
          args="$(eval '' if arg('standalone') else 'sea_target_geolocation/LcmBridge ' + arg('manager'))"
          output="screen" respawn="$(arg respawn)" required="$(eval not arg('respawn'))">
      <param name="lcm_url" value="$(arg lcm_url)"/>
      <param name="ins_channel" value="$(arg ins_channel)"/>
      <param name="pod_channel" value="$(arg pod_channel)"/>
      <param name="detections_channel" value="$(arg detections_channel)"/>
      <param name="stale_s" value="$(arg stale_s)"/>
    </node>
  </group>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(dirname)/../rviz/seageo.rviz"/>
</launch>

<launch>
  <!-- The geolocation graph (SPEC §6): FrameChain, AttitudeFilter (when use_filter),
       Geolocator, Tracker (when tracking), as nodelets in one manager or (standalone:=true) as plain nodes.
       Inputs: ins, pod, detections in the namespace ns. Included by live_lcm.launch,
       live_ros.launch and replay.launch; usable on its own. -->
  <arg name="ns" default="seageo" doc="namespace of every topic and node"/>
  <arg name="config_files" default="$(find sea_target_geolocation)/config/default.yaml"
       doc="comma-separated YAML files applied in order, as repeated seageo --config (add the calibrate output last)"/>
  <arg name="use_filter" default="false" doc="line of sight from the AttitudeFilter instead of the raw chain"/>
  <arg name="standalone" default="false" doc="plain nodes instead of nodelets"/>
  <arg name="manager" default="seageo_manager" doc="nodelet manager (in ns)"/>
  <arg name="start_manager" default="true" doc="start the manager here (false: load into an existing one)"/>
  <arg name="wait_s" default="0.5" doc="longest wait (wall s) of a detection for the INS/pod streams to pass its stamp"/>
  <arg name="stale_s" default="1.0" doc="silence (wall s) after which diagnostics call a stream stale"/>
  <arg name="markers" default="true" doc="publish rviz markers"/>
  <arg name="marker_rate_hz" default="10" doc="how often the markers are redrawn (from the newest image)"/>
  <arg name="camera_frame" default="pod_camera_optical" doc="TF frame of the camera the Geolocator looks up"/>
  <arg name="datum" default="first_fix" doc="'lat lon height' of the map frame, or first_fix (the first INS fix of this launch, kept on the parameter server so that a restarted FrameChain keeps map where it was)"/>
  <arg name="every_frame" default="true" doc="the detector sends every image, also those without targets: skipped frame numbers are images lost (warned)"/>
  <arg name="tracking" default="true" doc="run the Tracker (tracks of each target: tracks, tracks/ID/fix, track_markers)"/>
  <arg name="image_topic" default="none" doc="camera images (sensor_msgs/Image) the overlay draws the results on, or none"/>

  <arg name="_nodelet" value="$(eval not arg('standalone'))"/>
  <!-- One id per roslaunch: what the jobs keep on the parameter server (the first-fix
       datum, the last frame number) lasts as long as this launch. -->
  <arg name="_graph_id" value="$(anon seageo_graph)"/>
  <arg name="ins_topic" default="ins" doc="INS solutions (InsSolution), relative to ns"/>
  <arg name="pod_topic" default="pod" doc="pod states (PodState), relative to ns"/>
  <arg name="detections_topic" default="detections" doc="detections (DetectionArray), relative to ns"/>
  <group ns="$(arg ns)">
    <remap from="ins" to="$(arg ins_topic)"/>
    <remap from="pod" to="$(arg pod_topic)"/>
    <remap from="detections" to="$(arg detections_topic)"/>

    <node if="$(eval arg('_nodelet') and arg('start_manager'))" pkg="nodelet" type="nodelet" name="$(arg manager)"
          args="manager" output="screen">
      <param name="num_worker_threads" value="4"/>
    </node>

    <node pkg="$(eval 'nodelet' if arg('_nodelet') else 'sea_target_geolocation')"
          type="$(eval 'nodelet' if arg('_nodelet') else 'frame_chain_node')" name="frame_chain"
          args="$(eval 'load sea_target_geolocation/FrameChain ' + arg('manager') if arg('_nodelet') else '')"
          output="screen">
      <rosparam param="config_files" subst_value="true">[$(arg config_files)]</rosparam>
      <param if="$(eval arg('datum') != 'first_fix')" name="datum_lat_deg" value="$(eval float(arg('datum').split()[0]))"/>
      <param if="$(eval arg('datum') != 'first_fix')" name="datum_lon_deg" value="$(eval float(arg('datum').split()[1]))"/>
      <param if="$(eval arg('datum') != 'first_fix')" name="datum_height_m" value="$(eval float(arg('datum').split()[2]))"/>
      <param name="stale_s" value="$(arg stale_s)"/>
      <param name="graph_id" value="$(arg _graph_id)"/>
    </node>

    <node if="$(arg use_filter)" pkg="$(eval 'nodelet' if arg('_nodelet') else 'sea_target_geolocation')"
          type="$(eval 'nodelet' if arg('_nodelet') else 'attitude_filter_node')" name="attitude_filter"
          args="$(eval 'load sea_target_geolocation/AttitudeFilter ' + arg('manager') if arg('_nodelet') else '')"
          output="screen">
      <rosparam param="config_files" subst_value="true">[$(arg config_files)]</rosparam>
      <param name="wait_s" value="$(arg wait_s)"/>
      <param name="stale_s" value="$(arg stale_s)"/>
    </node>

    <node pkg="$(eval 'nodelet' if arg('_nodelet') else 'sea_target_geolocation')"
          type="$(eval 'nodelet' if arg('_nodelet') else 'geolocator_node')" name="geolocator"
          args="$(eval 'load sea_target_geolocation/Geolocator ' + arg('manager') if arg('_nodelet') else '')"
          output="screen">
      <rosparam param="config_files" subst_value="true">[$(arg config_files)]</rosparam>
      <param name="use_filter" value="$(arg use_filter)"/>
      <param name="wait_s" value="$(arg wait_s)"/>
      <param name="stale_s" value="$(arg stale_s)"/>
      <param name="markers" value="$(arg markers)"/>
      <param name="marker_rate_hz" value="$(arg marker_rate_hz)"/>
      <param name="camera_frame" value="$(arg camera_frame)"/>
      <param name="every_frame" value="$(arg every_frame)"/>
      <param name="graph_id" value="$(arg _graph_id)"/>
    </node>

    <node if="$(arg tracking)" pkg="$(eval 'nodelet' if arg('_nodelet') else 'sea_target_geolocation')"
          type="$(eval 'nodelet' if arg('_nodelet') else 'tracker_node')" name="tracker"
          args="$(eval 'load sea_target_geolocation/Tracker ' + arg('manager') if arg('_nodelet') else '')"
          output="screen">
      <rosparam param="config_files" subst_value="true">[$(arg config_files)]</rosparam>
      <param name="markers" value="$(arg markers)"/>
      <param name="stale_s" value="$(arg stale_s)"/>
    </node>

    <node if="$(eval arg('image_topic') != 'none')" pkg="$(eval 'nodelet' if arg('_nodelet') else 'sea_target_geolocation')"
          type="$(eval 'nodelet' if arg('_nodelet') else 'image_overlay_node')" name="image_overlay"
          args="$(eval 'load sea_target_geolocation/ImageOverlay ' + arg('manager') if arg('_nodelet') else '')"
          output="screen">
      <remap from="image" to="$(arg image_topic)"/>
    </node>
  </group>
</launch>

<launch>
  <!-- The geolocation graph (docs/ros.md): FrameChain, AttitudeFilter (unless use_filter is
       false), Geolocator, Tracker (when tracking), CotSender (when cot), KlvBridge (when
       klv_url), ImageOverlay (when image_topic, or klv_video), as nodelets in one manager or (standalone:=true) as plain nodes. Inputs: ins, pod,
       detections in the namespace ns, or the standard messages (standard_inputs:=true).
       Included by live_lcm.launch, live_ros.launch and replay.launch (which pass all
       their args); usable on its own. With respawn (the default) a job that dies is
       started again (in nodelet mode the manager, and the loaders put the nodelets back
       into it), while the guard, the one required node, stops the launch when the
       configuration cannot load; respawn:=false makes every job required instead. -->
  <arg name="ns" default="seageo" doc="namespace of every topic and node"/>
  <arg name="config_files" default="$(find sea_target_geolocation)/config/default.yaml"
       doc="comma-separated YAML files applied in order, as repeated seageo --config (add the calibrate output last)"/>
  <arg name="use_filter" default="config" doc="line of sight from the AttitudeFilter: true, false, or config (filter.enabled of the configuration)"/>
  <arg name="standalone" default="false" doc="plain nodes instead of nodelets"/>
  <arg name="respawn" default="true" doc="start a job that dies again (nodelet mode: the manager, its nodelets reloaded); false: every job required, one that dies ends the launch"/>
  <arg name="manager" default="seageo_manager" doc="nodelet manager (in ns)"/>
  <arg name="start_manager" default="true" doc="start the manager here (false: load into an existing one)"/>
  <arg name="wait_s" default="0.5" doc="longest wait (wall s) of a detection for the INS/pod streams to pass its stamp"/>
  <arg name="stale_s" default="1.0" doc="silence (wall s) after which diagnostics call a stream stale"/>
  <arg name="markers" default="true" doc="publish rviz markers (Geolocator and Tracker)"/>
  <arg name="marker_rate_hz" default="10" doc="how often the Geolocator's markers are redrawn (from the newest image)"/>
  <arg name="marker_scale" default="1.0" doc="size of the rviz markers (1: sized for the shipped operator's view, 2 px a metre)"/>
  <arg name="track_length" default="2000" doc="platform track points the Geolocator draws"/>
  <arg name="max_fix_topics" default="256" doc="most targets/ID/fix and tracks/ID/fix topics (ids beyond: in the diagnostics)"/>
  <arg name="history_s" default="120" doc="track history the Tracker draws (s)"/>
  <arg name="landmarks" default="" doc="landmarks.csv: known positions in view for the Tracker's calibration diagnostic (empty: none)"/>
  <arg name="datum" default="first_fix" doc="'lat lon height' of the map frame, or first_fix (the first INS fix of this launch, kept on the parameter server so that a restarted FrameChain keeps map where it was)"/>
  <arg name="every_frame" default="true" doc="the detector sends every image, also those without targets: skipped frame numbers are images lost (warned)"/>
  <arg name="tracking" default="true" doc="run the Tracker (tracks of each target: tracks, tracks/ID/fix, track_markers)"/>
  <arg name="cot" default="false" doc="run the CotSender: confirmed tracks and the platform as Cursor-on-Target events to TAK"/>
  <arg name="cot_destination" default="udp://239.2.3.1:6969" doc="with cot: udp://GROUP_OR_HOST:PORT[?ttl=N] (TAK's SA multicast by default), tcp://HOST:8087 (TAK Server's plain-text input) or tls://HOST:8089 (its TLS input: cot_tls_*)"/>
  <arg name="cot_platform" default="true" doc="with cot: also send the platform with its sensor's field of view (from ins and pod)"/>
  <arg name="cot_retry_s" default="5" doc="with cot: wait before a refused or failed TCP or TLS connection is tried again (s)"/>
  <arg name="cot_tls_ca" default="" doc="with cot_destination tls://: the CA that signed TAK Server's certificate (PEM, or its truststore .p12)"/>
  <arg name="cot_tls_cert" default="" doc="with cot_destination tls://: our client certificate (PEM, or the .p12 TAK Server made for us, key included)"/>
  <arg name="cot_tls_key" default="" doc="with cot_destination tls:// and a PEM certificate: its private key (PEM)"/>
  <arg name="cot_tls_password" default="" doc="with cot_destination tls://: the password of the .p12 files or of an encrypted key (TAK's default is atakatak)"/>
  <arg name="klv_url" default="" doc="a pod's MISB ST 0601 KLV live: udp://HOST:PORT (MPEG-TS) or a .ts file; the KlvBridge publishes ins and pod from it, and every job takes ST 0601's conventions (empty: no KlvBridge)"/>
  <arg name="klv_timeout_s" default="2" doc="with klv_url: a stream silent this long is opened again (s)"/>
  <arg name="klv_retry_s" default="1" doc="with klv_url: wait before the stream is opened again (s)"/>
  <arg name="klv_video" default="false" doc="with klv_url: decode the stream's video and publish it on image (sensor_msgs/Image, stamped on the KLV clock); the overlay draws on it unless image_topic names another camera"/>
  <arg name="image_topic" default="none" doc="camera images (sensor_msgs/Image) the overlay draws the results on, or none"/>
  <arg name="overlay_wait_s" default="0.3" doc="longest wait (wall s) of an image for its results in the overlay"/>
  <arg name="box_px" default="24" doc="size of the overlay's boxes (px)"/>
  <arg name="match_tolerance_s" default="0.0167" doc="the overlay pairs an image with the results stamped nearest to it within this (s; half a frame at 30 Hz)"/>
  <arg name="ins_topic" default="ins" doc="INS solutions (InsSolution), relative to ns"/>
  <arg name="pod_topic" default="pod" doc="pod states (PodState), relative to ns"/>
  <arg name="detections_topic" default="detections" doc="detections (DetectionArray), relative to ns"/>
  <arg name="point_topic" default="/clicked_point" doc="positions to point the pod at (geometry_msgs/PointStamped in any TF frame; rviz's Publish Point) → pod_pointing"/>
  <arg name="viewer" default="false" doc="open the clickable viewer (an OpenCV window: click a pixel to locate it)"/>
  <arg name="viewer_image" default="image_overlay" doc="what the viewer shows (relative to ns): the overlay, or a camera topic"/>
  <arg name="pixel_id" default="-1" doc="target id of the results of clicked pixels (pixel_geolocations)"/>
  <arg name="camera_info" default="false" doc="the camera from sensor_msgs/CameraInfo on camera_info_topic (K, plumb-bob D; its focal length replaces the pod's)"/>
  <arg name="camera_info_topic" default="camera_info" doc="with camera_info: the CameraInfo topic, relative to ns"/>
  <arg name="standard_inputs" default="false" doc="INS from NavSatFix + Imu (and the gimbal from JointState): the StandardInputs job publishes ins (and pod)"/>
  <arg name="fix_topic" default="fix" doc="with standard_inputs: sensor_msgs/NavSatFix of the INS, relative to ns"/>
  <arg name="imu_topic" default="imu" doc="with standard_inputs: sensor_msgs/Imu, orientation of base_link in ENU (REP-103/145), relative to ns"/>
  <arg name="standard_gimbal" default="true" doc="with standard_inputs: the gimbal from joint_states too (false: your driver publishes PodState)"/>
  <arg name="joint_states_topic" default="joint_states" doc="with standard_gimbal: sensor_msgs/JointState of the gimbal, relative to ns"/>
  <arg name="pan_joint" default="pan" doc="JointState name of the pan joint"/>
  <arg name="tilt_joint" default="tilt" doc="JointState name of the tilt joint"/>
  <arg name="pan_sign" default="1" doc="PodState pan = pan_sign × the pan joint's position (1 or -1)"/>
  <arg name="tilt_sign" default="1" doc="PodState tilt = tilt_sign × the tilt joint's position (1 or -1)"/>
  <arg name="roll_joint" default="" doc="JointState name of a three-axis gimbal's roll joint (empty: no roll)"/>
  <arg name="roll_sign" default="1" doc="PodState roll = roll_sign × the roll joint's position (1 or -1)"/>
  <arg name="focal_mm" default="0" doc="with standard_gimbal: the lens focal length (mm), required"/>
  <arg name="pixel_topic" default="clicked_pixel" doc="pixels to locate (geometry_msgs/PointStamped: x = u, y = v, stamp = image time), relative to ns"/>

  <arg name="_nodelet" value="$(eval not arg('standalone'))"/>
  <arg name="_required" value="$(eval not arg('respawn'))"/>
  <!-- One id per roslaunch: what the jobs keep on the parameter server (the first-fix
       datum, the last frame number) lasts as long as this launch. -->
  <arg name="_graph_id" value="$(anon seageo_graph)"/>
  <group ns="$(arg ns)">
    <remap from="ins" to="$(arg ins_topic)"/>
    <remap from="pod" to="$(arg pod_topic)"/>
    <remap from="detections" to="$(arg detections_topic)"/>
    <remap from="clicked_pixel" to="$(arg pixel_topic)"/>
    <remap from="point_at" to="$(arg point_topic)"/>
    <remap from="camera_info" to="$(arg camera_info_topic)"/>

    <!-- Loads the configuration once: when it cannot, the launch stops (the one node
         that is always required; it stays up doing nothing). -->
    <node pkg="sea_target_geolocation" type="config_guard" name="config_guard" output="screen" required="true">
      <rosparam param="config_files" subst_value="true">[$(arg config_files)]</rosparam>
      <param name="standard_inputs" value="$(arg standard_inputs)"/>
    </node>

    <!-- Every job reads it (up the namespace): set always, so that an earlier launch's stays no longer. -->
    <param name="klv_conventions" value="$(eval arg('klv_url') != '')"/>

    <node if="$(eval arg('_nodelet') and arg('start_manager'))" pkg="nodelet" type="nodelet" name="$(arg manager)"
          args="manager" output="screen" respawn="$(arg respawn)" required="$(arg _required)">
      <param name="num_worker_threads" value="4"/>
    </node>

    <node if="$(eval arg('klv_url') != '')" pkg="sea_target_geolocation"
          type="$(eval 'nodelet_loader' if arg('_nodelet') else 'klv_bridge_node')" name="klv_bridge"
          args="$(eval 'sea_target_geolocation/KlvBridge ' + arg('manager') if arg('_nodelet') else '')"
          output="screen" respawn="$(arg respawn)" required="$(arg _required)">
      <rosparam param="config_files" subst_value="true">[$(arg config_files)]</rosparam>
      <param name="url" value="$(arg klv_url)"/>
      <param name="timeout_s" value="$(arg klv_timeout_s)"/>
      <param name="retry_s" value="$(arg klv_retry_s)"/>
      <param name="video" value="$(arg klv_video)"/>
    </node>

    <node if="$(arg standard_inputs)" pkg="sea_target_geolocation"
          type="$(eval 'nodelet_loader' if arg('_nodelet') else 'standard_inputs_node')" name="standard_inputs"
          args="$(eval 'sea_target_geolocation/StandardInputs ' + arg('manager') if arg('_nodelet') else '')"
          output="screen" respawn="$(arg respawn)" required="$(arg _required)">
      <remap from="fix" to="$(arg fix_topic)"/>
      <remap from="imu" to="$(arg imu_topic)"/>
      <remap from="joint_states" to="$(arg joint_states_topic)"/>
      <rosparam param="config_files" subst_value="true">[$(arg config_files)]</rosparam>
      <param name="gimbal" value="$(arg standard_gimbal)"/>
      <param name="pan_joint" value="$(arg pan_joint)"/>
      <param name="tilt_joint" value="$(arg tilt_joint)"/>
      <param name="pan_sign" value="$(arg pan_sign)"/>
      <param name="tilt_sign" value="$(arg tilt_sign)"/>
      <param name="roll_joint" value="$(arg roll_joint)"/>
      <param name="roll_sign" value="$(arg roll_sign)"/>
      <param name="focal_mm" value="$(arg focal_mm)"/>
      <param name="wait_s" value="$(arg wait_s)"/>
      <param name="stale_s" value="$(arg stale_s)"/>
    </node>

    <node pkg="sea_target_geolocation" type="$(eval 'nodelet_loader' if arg('_nodelet') else 'frame_chain_node')" name="frame_chain"
          args="$(eval 'sea_target_geolocation/FrameChain ' + arg('manager') if arg('_nodelet') else '')" output="screen" respawn="$(arg respawn)" required="$(arg _required)">
      <rosparam param="config_files" subst_value="true">[$(arg config_files)]</rosparam>
      <param if="$(eval arg('datum') != 'first_fix')" name="datum_lat_deg" value="$(eval float(arg('datum').split()[0]))"/>
      <param if="$(eval arg('datum') != 'first_fix')" name="datum_lon_deg" value="$(eval float(arg('datum').split()[1]))"/>
      <param if="$(eval arg('datum') != 'first_fix')" name="datum_height_m" value="$(eval float(arg('datum').split()[2]))"/>
      <param name="stale_s" value="$(arg stale_s)"/>
      <param name="graph_id" value="$(arg _graph_id)"/>
    </node>

    <node if="$(eval arg('use_filter') != 'false')" pkg="sea_target_geolocation"
          type="$(eval 'nodelet_loader' if arg('_nodelet') else 'attitude_filter_node')" name="attitude_filter"
          args="$(eval 'sea_target_geolocation/AttitudeFilter ' + arg('manager') if arg('_nodelet') else '')" output="screen" respawn="$(arg respawn)" required="$(arg _required)">
      <rosparam param="config_files" subst_value="true">[$(arg config_files)]</rosparam>
      <param if="$(eval arg('use_filter') != 'config')" name="use_filter" value="$(arg use_filter)"/>
      <param name="wait_s" value="$(arg wait_s)"/>
      <param name="stale_s" value="$(arg stale_s)"/>
    </node>

    <node pkg="sea_target_geolocation" type="$(eval 'nodelet_loader' if arg('_nodelet') else 'geolocator_node')" name="geolocator"
          args="$(eval 'sea_target_geolocation/Geolocator ' + arg('manager') if arg('_nodelet') else '')" output="screen" respawn="$(arg respawn)" required="$(arg _required)">
      <rosparam param="config_files" subst_value="true">[$(arg config_files)]</rosparam>
      <param if="$(eval arg('use_filter') != 'config')" name="use_filter" value="$(arg use_filter)"/>
      <param name="wait_s" value="$(arg wait_s)"/>
      <param name="stale_s" value="$(arg stale_s)"/>
      <param name="markers" value="$(arg markers)"/>
      <param name="marker_rate_hz" value="$(arg marker_rate_hz)"/>
      <param name="marker_scale" value="$(arg marker_scale)"/>
      <!-- One label a target: the Tracker's when it runs. -->
      <param name="labels" value="$(eval not arg('tracking'))"/>
      <param name="track_length" value="$(arg track_length)"/>
      <param name="max_fix_topics" value="$(arg max_fix_topics)"/>
      <param name="every_frame" value="$(arg every_frame)"/>
      <param name="pixel_id" value="$(arg pixel_id)"/>
      <param name="camera_info" value="$(arg camera_info)"/>
      <param name="graph_id" value="$(arg _graph_id)"/>
    </node>

    <node if="$(arg tracking)" pkg="sea_target_geolocation" type="$(eval 'nodelet_loader' if arg('_nodelet') else 'tracker_node')"
          name="tracker" args="$(eval 'sea_target_geolocation/Tracker ' + arg('manager') if arg('_nodelet') else '')" output="screen"
          respawn="$(arg respawn)" required="$(arg _required)">
      <rosparam param="config_files" subst_value="true">[$(arg config_files)]</rosparam>
      <param name="markers" value="$(arg markers)"/>
      <param name="marker_scale" value="$(arg marker_scale)"/>
      <param name="history_s" value="$(arg history_s)"/>
      <param name="landmarks" value="$(arg landmarks)"/>
      <param name="max_fix_topics" value="$(arg max_fix_topics)"/>
      <param name="stale_s" value="$(arg stale_s)"/>
    </node>

    <node if="$(eval arg('cot') and arg('tracking'))" pkg="sea_target_geolocation"
          type="$(eval 'nodelet_loader' if arg('_nodelet') else 'cot_sender_node')" name="cot_sender"
          args="$(eval 'sea_target_geolocation/CotSender ' + arg('manager') if arg('_nodelet') else '')" output="screen"
          respawn="$(arg respawn)" required="$(arg _required)">
      <rosparam param="config_files" subst_value="true">[$(arg config_files)]</rosparam>
      <param name="destination" value="$(arg cot_destination)"/>
      <param name="platform" value="$(arg cot_platform)"/>
      <param name="retry_s" value="$(arg cot_retry_s)"/>
      <param name="tls_ca" value="$(arg cot_tls_ca)"/>
      <param name="tls_cert" value="$(arg cot_tls_cert)"/>
      <param name="tls_key" value="$(arg cot_tls_key)"/>
      <param name="tls_password" value="$(arg cot_tls_password)"/>
      <param name="stale_s" value="$(arg stale_s)"/>
    </node>

    <node if="$(eval arg('image_topic') != 'none' or (arg('klv_video') and arg('klv_url') != ''))" pkg="sea_target_geolocation"
          type="$(eval 'nodelet_loader' if arg('_nodelet') else 'image_overlay_node')" name="image_overlay"
          args="$(eval 'sea_target_geolocation/ImageOverlay ' + arg('manager') if arg('_nodelet') else '')" output="screen"
          respawn="$(arg respawn)" required="$(arg _required)">
      <remap from="image" to="$(eval arg('image_topic') if arg('image_topic') != 'none' else 'image')"/>
      <param name="wait_s" value="$(arg overlay_wait_s)"/>
      <param name="box_px" value="$(arg box_px)"/>
      <param name="match_tolerance_s" value="$(arg match_tolerance_s)"/>
      <param name="stale_s" value="$(arg stale_s)"/>
    </node>

    <node if="$(arg viewer)" pkg="sea_target_geolocation" type="pixel_viewer_node" name="pixel_viewer" output="screen">
      <remap from="image" to="$(arg viewer_image)"/>
    </node>
  </group>
</launch>

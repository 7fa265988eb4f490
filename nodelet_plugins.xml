<library path="lib/libsea_target_geolocation_nodelets">
  <class name="sea_target_geolocation/LcmBridge" type="sea_target_geolocation::LcmBridgeNodelet"
         base_class_type="nodelet::Nodelet">
    <description>LCM channels INS, POD, DETECTIONS to the ROS messages ins, pod, detections; the LCM loop
      in its own thread; every message decoded and validated.</description>
  </class>
  <class name="sea_target_geolocation/FrameChain" type="sea_target_geolocation::FrameChainNodelet"
         base_class_type="nodelet::Nodelet">
    <description>INS and pod messages to the TF tree earth → map → base_link → pod_base → pod_pan →
      pod_camera → pod_camera_optical (installation static, from the same YAML as seageo).</description>
  </class>
  <class name="sea_target_geolocation/AttitudeFilter" type="sea_target_geolocation::AttitudeFilterNodelet"
         base_class_type="nodelet::Nodelet">
    <description>The adaptive line-of-sight filter of seageo process, live: ins + pod to line_of_sight.</description>
  </class>
  <class name="sea_target_geolocation/Geolocator" type="sea_target_geolocation::GeolocatorNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Detections located at the image stamp: geolocations (TargetGeolocationArray),
      targets/ID/fix (NavSatFix), markers (MarkerArray in map).</description>
  </class>
  <class name="sea_target_geolocation/ImageOverlay" type="sea_target_geolocation::ImageOverlayNodelet"
         base_class_type="nodelet::Nodelet">
    <description>The camera image with its located detections drawn (boxes, ids, lat/lon), published
      through image_transport as image_overlay.</description>
  </class>
  <class name="sea_target_geolocation/Tracker" type="sea_target_geolocation::TrackerNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Per-target tracks from the geolocations (seageo process's TargetTracker): tracks
      (TargetTrackArray), tracks/ID/fix (NavSatFix), track_markers (MarkerArray in map).</description>
  </class>
  <class name="sea_target_geolocation/StandardInputs" type="sea_target_geolocation::StandardInputsNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Standard messages as the graph's inputs: fix (NavSatFix) + imu (Imu, REP-103 orientation
      in ENU) → ins (InsSolution); joint_states (JointState) → pod (PodState).</description>
  </class>
  <class name="sea_target_geolocation/CotSender" type="sea_target_geolocation::CotSenderNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Confirmed tracks and the platform with its sensor as Cursor-on-Target events to TAK:
      UDP multicast or unicast, or TCP to TAK Server (destination), rate limited, retried.</description>
  </class>
  <class name="sea_target_geolocation/KlvBridge" type="sea_target_geolocation::KlvBridgeNodelet"
         base_class_type="nodelet::Nodelet">
    <description>A pod's MISB ST 0601 KLV live (MPEG-TS over UDP, libavformat) to ins and pod, at each
      packet's own time, by the mapping of seageo process --klv; reopened when the stream restarts.</description>
  </class>
</library>

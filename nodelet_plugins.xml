<library path="lib/libsea_target_geolocation_nodelets">
  <class name="sea_target_geolocation/FrameChain" type="sea_target_geolocation::FrameChainNodelet"
         base_class_type="nodelet::Nodelet">
    <description>INS and pod messages to the TF tree earth → map → base_link → pod_base → pod_pan →
      pod_camera → pod_camera_optical (installation static, from the same YAML as seageo).</description>
  </class>
</library>

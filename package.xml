<?xml version="1.0"?>
<package format="2">
  <name>sea_target_geolocation</name>
  <version>0.1.0</version>
  <description>
    Geolocation of sea-surface targets seen by an electro-optical/infrared gimbal pod
    and an INS: pixel → latitude, longitude and height with uncertainty, by exact
    intersection of the line of sight with the sea surface (WGS-84 + geoid + tide).
    A ROS-free core library, the seageo command-line log pipeline, and ROS 1 nodelets.
  </description>
  <maintainer email="sea-target-geolocation@example.org">sea_target_geolocation developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>
  <depend>std_msgs</depend>
  <depend>roscpp</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>diagnostic_updater</depend>
  <depend>cv_bridge</depend>
  <depend>image_transport</depend>
  <depend>tf2</depend>
  <depend>tf2_eigen</depend>
  <depend>tf2_ros</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>rosbag</depend>
  <depend>rosbag_storage</depend>
  <depend>roscpp_serialization</depend>
  <depend>roslz4</depend>
  <depend>bzip2</depend>
  <depend>eigen</depend>
  <depend>geographiclib</depend>
  <depend>proj</depend>
  <depend>libopencv-dev</depend>
  <depend>yaml-cpp</depend>
  <!-- rosdep keys as rosdistro's rosdep/base.yaml and python.yaml name them (rosdep/keys.yaml
       holds the same keys for the test that lints against them); liblcm-dev brings
       lcm-gen, libproj-dev (key proj) brings PROJ's grids (proj-data). -->
  <depend>liblcm-dev</depend>
  <depend>libdlib-dev</depend>
  <depend>libgeos-dev</depend>
  <depend>libssl-dev</depend>
  <depend>libavformat-dev</depend>
  <depend>libavcodec-dev</depend>
  <depend>libavutil-dev</depend>
  <depend>libswscale-dev</depend>
  <build_depend>cli11</build_depend>
  <exec_depend>rviz</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-numpy</exec_depend>

  <test_depend>gtest</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>xvfb</test_depend>
  <test_depend>python3-pil</test_depend>
  <test_depend>libxml2-utils</test_depend>
  <test_depend>gdal-bin</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>

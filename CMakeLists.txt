cmake_minimum_required(VERSION 3.16)
project(sea_target_geolocation VERSION 0.1.0 LANGUAGES CXX)

# Builds standalone (cmake -S . -B build; cmake --build build --target tests; ctest)
# and inside a catkin workspace. Debian's ROS is under /usr, not /opt/ros.

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)

find_package(catkin REQUIRED COMPONENTS
  message_generation std_msgs geometry_msgs sensor_msgs visualization_msgs diagnostic_msgs diagnostic_updater
  cv_bridge image_transport roscpp roscpp_serialization rosbag rosbag_storage roslz4 tf2 tf2_eigen tf2_ros nodelet pluginlib)
find_package(BZip2 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(GeographicLib REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core calib3d imgproc)
# (seageo view also links opencv_imgcodecs and opencv_highgui: only the command line.)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(PROJ REQUIRED IMPORTED_TARGET proj)
pkg_check_modules(LCM REQUIRED IMPORTED_TARGET lcm)
# MPEG-TS demultiplexing of KLV data streams (MISB ST 0601 in full-motion video):
# libavformat's headers at build time, the library loaded at run time (klv.cpp).
pkg_check_modules(LIBAV REQUIRED libavformat libavcodec libavutil)
find_program(LCM_GEN lcm-gen REQUIRED)

# --- ROS messages (msg/) -----------------------------------------------------------
add_message_files(FILES
  InsSolution.msg PodState.msg TargetDetection.msg DetectionArray.msg
  TargetGeolocation.msg TargetGeolocationArray.msg LineOfSight.msg TargetTrack.msg TargetTrackArray.msg)
add_service_files(FILES LocatePixel.srv PointPod.srv)
generate_messages(DEPENDENCIES std_msgs)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core ${PROJECT_NAME}_bag ${PROJECT_NAME}_ros
  CATKIN_DEPENDS message_runtime std_msgs geometry_msgs sensor_msgs visualization_msgs diagnostic_msgs
    diagnostic_updater cv_bridge image_transport roscpp roscpp_serialization rosbag rosbag_storage roslz4 tf2 tf2_eigen tf2_ros nodelet pluginlib
  DEPENDS GeographicLib OpenCV BZip2
)

# Warnings are errors on our own targets only.
set(SEAGEO_WARNINGS -Wall -Wextra -Werror)

# --- LCM types (lcm/*.lcm → C++ headers at build time) --------------------------
set(SEAGEO_LCM_TYPES ins_t pod_t gimbal3_t detections_t)
set(SEAGEO_LCM_DIR ${CMAKE_CURRENT_BINARY_DIR}/lcmtypes)
set(SEAGEO_LCM_HEADERS)
foreach(type ${SEAGEO_LCM_TYPES})
  list(APPEND SEAGEO_LCM_HEADERS ${SEAGEO_LCM_DIR}/seageo_lcm/${type}.hpp)
  list(APPEND SEAGEO_LCM_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/lcm/${type}.lcm)
endforeach()
add_custom_command(
  OUTPUT ${SEAGEO_LCM_HEADERS}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${SEAGEO_LCM_DIR}
  COMMAND ${LCM_GEN} --cpp --cpp-hpath ${SEAGEO_LCM_DIR} ${SEAGEO_LCM_SOURCES}
  DEPENDS ${SEAGEO_LCM_SOURCES}
  COMMENT "lcm-gen: C++ headers for the LCM types")
add_custom_target(${PROJECT_NAME}_lcmtypes DEPENDS ${SEAGEO_LCM_HEADERS})
# LCM 1.3's lcm_coretypes.h decodes doubles through an int64_t* cast. Under strict
# aliasing GCC -O2 may read the double before the decode writes it (seen: every
# decoded double was 0). Every file that includes generated LCM types needs this.
set(SEAGEO_LCM_COMPILE_OPTIONS -fno-strict-aliasing)

# ROS headers for the ROS layer, its nodes and tests (the core does not include any).
include_directories(SYSTEM ${catkin_INCLUDE_DIRS})

# --- ROS-free core -------------------------------------------------------------
add_library(${PROJECT_NAME}_core
  src/core/analysis.cpp
  src/core/attitude_filter.cpp
  src/core/calibration.cpp
  src/core/camera.cpp
  src/core/config.cpp
  src/core/csv.cpp
  src/core/distribution.cpp
  src/core/frame_chain.cpp
  src/core/frame_sequence.cpp
  src/core/geodesy.cpp
  src/core/geolocator.cpp
  src/core/gimbal.cpp
  src/core/image_annotation.cpp
  src/core/image_times.cpp
  src/core/klv.cpp
  src/core/klv_streams.cpp
  src/core/lcm_codec.cpp
  src/core/lcm_log.cpp
  src/core/lcm_receiver.cpp
  src/core/line_of_sight.cpp
  src/core/map_shapes.cpp
  src/core/map_writer.cpp
  src/core/plot_data.cpp
  src/core/memory.cpp
  src/core/numbers.cpp
  src/core/observations.cpp
  src/core/output_file.cpp
  src/core/pipeline.cpp
  src/core/pointing.cpp
  src/core/pose_timeline.cpp
  src/core/report.cpp
  src/core/results_writer.cpp
  src/core/rotations.cpp
  src/core/simulator.cpp
  src/core/status.cpp
  src/core/stream_csv.cpp
  src/core/streams.cpp
  src/core/strict_yaml.cpp
  src/core/surface.cpp
  src/core/target_tracker.cpp
  src/core/text.cpp
  src/core/time_matching.cpp
  src/core/track_exports.cpp
  src/core/track_log.cpp
  src/core/track_report.cpp
  src/core/truth.cpp
  src/core/unit_checks.cpp
  src/core/uncertainty.cpp
  src/core/validation.cpp
)
target_include_directories(${PROJECT_NAME}_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
# (GeographicLib's headers are in /usr/include; OpenCV's come with its imported targets.)
target_link_libraries(${PROJECT_NAME}_core
  PUBLIC Eigen3::Eigen ${GeographicLib_LIBRARIES} ${OpenCV_LIBS}
  PRIVATE yaml-cpp PkgConfig::PROJ PkgConfig::LCM ${CMAKE_DL_LIBS})
# libavformat's headers only: klv.cpp loads the library when a transport stream is met.
target_include_directories(${PROJECT_NAME}_core PRIVATE ${LIBAV_INCLUDE_DIRS})
# The generated LCM headers: used inside this package only (the bridge, the tests).
#catkin_lint: ignore_once missing_directory external_interface_path
target_include_directories(${PROJECT_NAME}_core PUBLIC $<BUILD_INTERFACE:${SEAGEO_LCM_DIR}>)
add_dependencies(${PROJECT_NAME}_core ${PROJECT_NAME}_lcmtypes)
set_source_files_properties(src/core/lcm_codec.cpp PROPERTIES COMPILE_OPTIONS "${SEAGEO_LCM_COMPILE_OPTIONS}")
target_compile_options(${PROJECT_NAME}_core PRIVATE ${SEAGEO_WARNINGS})
set_target_properties(${PROJECT_NAME}_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

# --- ROS messages ↔ core types, bags: all the command line needs of ROS ---------------
# Only rosbag_storage and the serialization: the command line loads ~60 fewer shared
# libraries than with the live layer (roscpp, tf2, image_transport), which cut its
# start-up from 0.15 s to ~0.05 s.
add_library(${PROJECT_NAME}_bag
  src/ros/bag_images.cpp
  src/ros/bag_io.cpp
  src/ros/conversions.cpp)
# (roslz4 and bzip2: the chunks of a bag read without its index, see bag_io.cpp)
target_link_libraries(${PROJECT_NAME}_bag PUBLIC ${PROJECT_NAME}_core ${rosbag_storage_LIBRARIES} ${roscpp_serialization_LIBRARIES}
  PRIVATE ${roslz4_LIBRARIES} BZip2::BZip2)
target_compile_options(${PROJECT_NAME}_bag PRIVATE ${SEAGEO_WARNINGS})
add_dependencies(${PROJECT_NAME}_bag ${PROJECT_NAME}_generate_messages_cpp)

# --- ROS layer: the live jobs -------------------------------------------------------
add_library(${PROJECT_NAME}_ros
  src/ros/frame_chain.cpp
  src/ros/frame_chain_publisher.cpp
  src/ros/fix_topics.cpp
  src/ros/graph_memory.cpp
  src/ros/image_overlay.cpp
  src/ros/lcm_bridge.cpp
  src/ros/live_attitude_filter.cpp
  src/ros/live_geolocator.cpp
  src/ros/live_tracker.cpp
  src/ros/markers.cpp
  src/ros/pixel_viewer.cpp
  src/ros/standard_inputs.cpp
  src/ros/stream_monitor.cpp)
target_link_libraries(${PROJECT_NAME}_ros PUBLIC ${PROJECT_NAME}_bag ${catkin_LIBRARIES})
target_compile_options(${PROJECT_NAME}_ros PRIVATE ${SEAGEO_WARNINGS})
add_dependencies(${PROJECT_NAME}_ros ${PROJECT_NAME}_generate_messages_cpp)

# --- nodelets and nodes (each only constructs its job class) ------------------------
add_library(${PROJECT_NAME}_nodelets src/nodelets/nodelets.cpp)
target_link_libraries(${PROJECT_NAME}_nodelets PRIVATE ${PROJECT_NAME}_ros)
target_compile_options(${PROJECT_NAME}_nodelets PRIVATE ${SEAGEO_WARNINGS})
set(SEAGEO_NODES lcm_bridge_node frame_chain_node attitude_filter_node geolocator_node image_overlay_node tracker_node
  standard_inputs_node)
foreach(node ${SEAGEO_NODES})
  add_executable(${node} src/nodes/${node}.cpp)
  target_link_libraries(${node} PRIVATE ${PROJECT_NAME}_ros)
  target_compile_options(${node} PRIVATE ${SEAGEO_WARNINGS})
  # rosrun and roslaunch find nodes in devel/lib/<package> (catkin's default).
endforeach()
# The launch files' nodelet loader (a respawned job loads at once, and into a restarted
# manager) and their guard (a configuration that cannot load stops the launch).
foreach(node nodelet_loader config_guard)
  add_executable(${node} src/nodes/${node}.cpp)
  target_link_libraries(${node} PRIVATE ${PROJECT_NAME}_ros)
  target_compile_options(${node} PRIVATE ${SEAGEO_WARNINGS})
endforeach()
# The clickable viewer: a node only (its window needs the main thread), with highgui.
add_executable(pixel_viewer_node src/nodes/pixel_viewer_node.cpp)
target_link_libraries(pixel_viewer_node PRIVATE ${PROJECT_NAME}_ros opencv_highgui)
target_compile_options(pixel_viewer_node PRIVATE ${SEAGEO_WARNINGS})

# --- command line --------------------------------------------------------------
add_executable(seageo
  src/cli/seageo.cpp
  src/cli/analyze_command.cpp
  src/cli/calibrate_command.cpp
  src/cli/child_process.cpp
  src/cli/common.cpp
  src/cli/convert_command.cpp
  src/cli/inputs.cpp
  src/cli/locate_command.cpp
  src/cli/point_command.cpp
  src/cli/process_command.cpp
  src/cli/simulate_command.cpp
)
target_link_libraries(seageo PRIVATE ${PROJECT_NAME}_core ${PROJECT_NAME}_bag CLI11::CLI11)
target_compile_definitions(seageo PRIVATE SEAGEO_SCRIPTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scripts")
target_compile_options(seageo PRIVATE ${SEAGEO_WARNINGS})
# `seageo view`, which seageo execs from beside itself (the GUI libraries load only then).
add_executable(seageo_view src/cli/view_main.cpp src/cli/view_command.cpp src/cli/common.cpp src/cli/inputs.cpp)
target_link_libraries(seageo_view PRIVATE ${PROJECT_NAME}_core ${PROJECT_NAME}_bag CLI11::CLI11 opencv_imgcodecs
  opencv_highgui)
target_compile_definitions(seageo_view PRIVATE SEAGEO_SCRIPTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scripts")
target_compile_options(seageo_view PRIVATE ${SEAGEO_WARNINGS})
add_dependencies(seageo seageo_view)
# Standalone builds put them at build/bin, where the README and the scripts look for
# seageo; in a catkin workspace they stay in devel/lib/<package> for rosrun.
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set_target_properties(seageo seageo_view PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endif()

# --- benchmarks (not part of the tests, not installed) ---------------------------
#catkin_lint: ignore uninstalled_target
add_executable(bench_core EXCLUDE_FROM_ALL bench/bench_core.cpp)
target_link_libraries(bench_core PRIVATE ${PROJECT_NAME}_core)
target_compile_options(bench_core PRIVATE ${SEAGEO_WARNINGS})
set_target_properties(bench_core PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_executable(bench_live EXCLUDE_FROM_ALL bench/bench_live.cpp)
target_link_libraries(bench_live PRIVATE ${PROJECT_NAME}_ros)
target_compile_options(bench_live PRIVATE ${SEAGEO_WARNINGS})
set_target_properties(bench_live PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_executable(bench_soak EXCLUDE_FROM_ALL bench/bench_soak.cpp)
target_link_libraries(bench_soak PRIVATE ${PROJECT_NAME}_ros)
target_compile_options(bench_soak PRIVATE ${SEAGEO_WARNINGS})
set_target_properties(bench_soak PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# --- fuzzers (clang, libFuzzer; configure with -DSEAGEO_FUZZERS=ON: fuzz/run_fuzzers.sh) ---
option(SEAGEO_FUZZERS "Build the libFuzzer targets (needs clang)" OFF)
if(SEAGEO_FUZZERS)
  set(SEAGEO_SANITIZE -fsanitize=address,undefined -fno-sanitize-recover=all)
  target_compile_options(${PROJECT_NAME}_core PRIVATE -fsanitize=fuzzer-no-link ${SEAGEO_SANITIZE} -g)
  target_link_options(${PROJECT_NAME}_core PUBLIC ${SEAGEO_SANITIZE})
  add_custom_target(fuzzers)
  set(SEAGEO_FUZZ_KINDS ins pod detections truth)
  foreach(kind_index RANGE 1 4)
    math(EXPR i "${kind_index} - 1")
    list(GET SEAGEO_FUZZ_KINDS ${i} kind)
    add_executable(fuzz_${kind}_csv EXCLUDE_FROM_ALL fuzz/fuzz_stream_csv.cpp)
    target_compile_definitions(fuzz_${kind}_csv PRIVATE SEAGEO_FUZZ_KIND=${kind_index})
    list(APPEND SEAGEO_FUZZ_TARGETS fuzz_${kind}_csv)
  endforeach()
  foreach(name observations stamp config lcm lcm_log klv)
    add_executable(fuzz_${name} EXCLUDE_FROM_ALL fuzz/fuzz_${name}.cpp)
    list(APPEND SEAGEO_FUZZ_TARGETS fuzz_${name})
  endforeach()
  foreach(target ${SEAGEO_FUZZ_TARGETS})
    target_link_libraries(${target} PRIVATE ${PROJECT_NAME}_core)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer ${SEAGEO_SANITIZE} -g)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer ${SEAGEO_SANITIZE})
    set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
    add_dependencies(fuzzers ${target})
  endforeach()
endif()

# --- tests ---------------------------------------------------------------------
include(CTest)
if(BUILD_TESTING)
  # Tests run with Debian's tools first (another python3 earlier on PATH breaks ROS).
  set(SEAGEO_TEST_PATH "PATH=/usr/bin:/bin:/usr/sbin:/sbin")
  find_package(GTest REQUIRED)
  include(GoogleTest)
  if(NOT TARGET tests)
    add_custom_target(tests)
  endif()
  set(SEAGEO_TESTS
    test_rotations test_camera test_geolocator test_surface test_uncertainty test_config test_csv
    test_time_matching test_pipeline test_calibration test_analysis test_attitude_filter test_output_file test_pose_timeline test_map_shapes
    test_target_tracker test_klv)
  foreach(name ${SEAGEO_TESTS})
    add_executable(${name} EXCLUDE_FROM_ALL test/${name}.cpp test/test_support.cpp)
    target_link_libraries(${name} PRIVATE ${PROJECT_NAME}_core GTest::gtest GTest::gtest_main)
    target_compile_options(${name} PRIVATE ${SEAGEO_WARNINGS})
    target_compile_definitions(${name} PRIVATE
      SEAGEO_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/test/data"
      SEAGEO_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config")
    add_dependencies(tests ${name})
    gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST)
  endforeach()
  target_link_libraries(test_surface PRIVATE PkgConfig::PROJ)  # PROJ's interpolation, to compare ours with
  add_dependencies(tests seageo)
  # Every language's messages (Python too: rostopic echo, rostest scripts).
  add_dependencies(tests ${PROJECT_NAME}_generate_messages)
  # The fuzz targets are built (with clang and libFuzzer) only by fuzz_smoke; here they are
  # compiled, not linked, with the tests, so that a change of the core's headers cannot
  # break them unseen until then.
  if(NOT SEAGEO_FUZZERS)
    foreach(kind_index RANGE 1 4)
      add_library(fuzz_compiles_csv_${kind_index} OBJECT EXCLUDE_FROM_ALL fuzz/fuzz_stream_csv.cpp)
      target_compile_definitions(fuzz_compiles_csv_${kind_index} PRIVATE SEAGEO_FUZZ_KIND=${kind_index})
      list(APPEND SEAGEO_FUZZ_COMPILES fuzz_compiles_csv_${kind_index})
    endforeach()
    foreach(name observations stamp config lcm lcm_log klv)
      add_library(fuzz_compiles_${name} OBJECT EXCLUDE_FROM_ALL fuzz/fuzz_${name}.cpp)
      list(APPEND SEAGEO_FUZZ_COMPILES fuzz_compiles_${name})
    endforeach()
    foreach(target ${SEAGEO_FUZZ_COMPILES})
      target_link_libraries(${target} PRIVATE ${PROJECT_NAME}_core)
      target_compile_options(${target} PRIVATE ${SEAGEO_WARNINGS} ${SEAGEO_LCM_COMPILE_OPTIONS})
      add_dependencies(tests ${target})
    endforeach()
  endif()
  # LCM through its own memq:// and file:// providers.
  add_executable(test_lcm EXCLUDE_FROM_ALL test/test_lcm.cpp)
  target_link_libraries(test_lcm PRIVATE ${PROJECT_NAME}_core PkgConfig::LCM GTest::gtest GTest::gtest_main)
  target_compile_options(test_lcm PRIVATE ${SEAGEO_WARNINGS} ${SEAGEO_LCM_COMPILE_OPTIONS})
  add_dependencies(tests test_lcm)
  gtest_discover_tests(test_lcm DISCOVERY_MODE PRE_TEST)
  # LCM multicast, only inside a network namespace of its own.
  add_executable(test_lcm_udpm EXCLUDE_FROM_ALL test/test_lcm_udpm.cpp)
  target_link_libraries(test_lcm_udpm PRIVATE ${PROJECT_NAME}_core PkgConfig::LCM GTest::gtest GTest::gtest_main)
  target_compile_options(test_lcm_udpm PRIVATE ${SEAGEO_WARNINGS} ${SEAGEO_LCM_COMPILE_OPTIONS})
  add_dependencies(tests test_lcm_udpm)
  add_test(NAME lcm_udpm_in_netns
    COMMAND /bin/bash ${CMAKE_CURRENT_SOURCE_DIR}/test/test_lcm_udpm.sh $<TARGET_FILE:test_lcm_udpm>)
  set_tests_properties(lcm_udpm_in_netns PROPERTIES TIMEOUT 60 SKIP_RETURN_CODE 77)
  add_test(NAME lcm_udpm_skips_without_namespaces
    COMMAND /bin/bash ${CMAKE_CURRENT_SOURCE_DIR}/test/test_lcm_udpm_skip.sh ${CMAKE_CURRENT_SOURCE_DIR}/test/test_lcm_udpm.sh)
  # ROS layer tests (no roscore needed).
  foreach(name test_frame_chain test_markers)
    add_executable(${name} EXCLUDE_FROM_ALL test/${name}.cpp)
    target_link_libraries(${name} PRIVATE ${PROJECT_NAME}_ros GTest::gtest GTest::gtest_main)
    target_compile_options(${name} PRIVATE ${SEAGEO_WARNINGS})
    add_dependencies(tests ${name})
    gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST)
  endforeach()
  # rostest: the FrameChain nodelet in a manager publishes the TF tree the core agrees with.
  add_executable(test_frame_chain_node EXCLUDE_FROM_ALL test/rostest/test_frame_chain_node.cpp)
  target_link_libraries(test_frame_chain_node PRIVATE ${PROJECT_NAME}_ros GTest::gtest)
  target_compile_options(test_frame_chain_node PRIVATE ${SEAGEO_WARNINGS})
  add_dependencies(tests test_frame_chain_node ${PROJECT_NAME}_nodelets)
  # (Not --text: with it rostest exits 0 even when the test fails.)
  add_test(NAME rostest_frame_chain
    COMMAND ${CATKIN_DEVEL_PREFIX}/env.sh rostest ${CMAKE_CURRENT_SOURCE_DIR}/test/rostest/frame_chain.test)
  set_tests_properties(rostest_frame_chain PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE
    ENVIRONMENT "ROS_HOME=${CMAKE_BINARY_DIR}/ros_home;${SEAGEO_TEST_PATH}")
  # rostest: the live jobs in one process (zero copy, LCM bridge, faults).
  add_executable(test_live_node EXCLUDE_FROM_ALL test/rostest/test_live_node.cpp)
  target_link_libraries(test_live_node PRIVATE ${PROJECT_NAME}_ros GTest::gtest)
  target_compile_options(test_live_node PRIVATE ${SEAGEO_WARNINGS} ${SEAGEO_LCM_COMPILE_OPTIONS})
  target_compile_definitions(test_live_node PRIVATE SEAGEO_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config")
  add_dependencies(tests test_live_node)
  add_test(NAME rostest_live
    COMMAND ${CATKIN_DEVEL_PREFIX}/env.sh rostest ${CMAKE_CURRENT_SOURCE_DIR}/test/rostest/live.test)
  set_tests_properties(rostest_live PROPERTIES TIMEOUT 180 RUN_SERIAL TRUE
    ENVIRONMENT "ROS_HOME=${CMAKE_BINARY_DIR}/ros_home;${SEAGEO_TEST_PATH}")
  # rostest: a simulated bag replayed through launch/replay.launch equals seageo process.
  add_executable(test_replay_node EXCLUDE_FROM_ALL test/rostest/test_replay_node.cpp)
  target_link_libraries(test_replay_node PRIVATE ${PROJECT_NAME}_ros GTest::gtest)
  target_compile_options(test_replay_node PRIVATE ${SEAGEO_WARNINGS})
  add_dependencies(tests test_replay_node ${PROJECT_NAME}_nodelets ${SEAGEO_NODES} nodelet_loader config_guard)
  foreach(variant nodelet node filter outages outages_filter loop restart_frame_chain kill_geolocator kill_manager)
    add_test(NAME rostest_replay_${variant}
      COMMAND ${CATKIN_DEVEL_PREFIX}/env.sh /bin/bash ${CMAKE_CURRENT_SOURCE_DIR}/test/rostest/replay.sh
              $<TARGET_FILE:seageo> ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/replay_${variant} ${variant})
    set_tests_properties(rostest_replay_${variant} PROPERTIES TIMEOUT 240 RUN_SERIAL TRUE
      ENVIRONMENT "ROS_HOME=${CMAKE_BINARY_DIR}/ros_home;${SEAGEO_TEST_PATH}")
  endforeach()
  # catkin_lint, warnings as errors (the ignores above say why each is ignored), with a
  # rosdep database built offline from rosdep/keys.yaml: a key rosdep cannot resolve fails.
  add_test(NAME catkin_lint COMMAND /bin/bash ${CMAKE_CURRENT_SOURCE_DIR}/test/tools/rosdep_lint.sh ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(catkin_lint PROPERTIES ENVIRONMENT "${SEAGEO_TEST_PATH}")
  # rostopic echo of what the graph publishes needs each message's Python class.
  add_test(NAME python_message_classes
    COMMAND /usr/bin/python3 -c "import std_msgs.msg, geometry_msgs.msg, sensor_msgs.msg, visualization_msgs.msg, diagnostic_msgs.msg, tf2_msgs.msg, rosgraph_msgs.msg")
  # Every launch file and argument combination passes roslaunch's check.
  add_test(NAME roslaunch_check
    COMMAND ${CATKIN_DEVEL_PREFIX}/env.sh /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test/launch/check_launch.py
            ${CMAKE_CURRENT_SOURCE_DIR}/launch)
  set_tests_properties(roslaunch_check PROPERTIES ENVIRONMENT "ROS_HOME=${CMAKE_BINARY_DIR}/ros_home;${SEAGEO_TEST_PATH}")
  # The README's launch-argument and parameter tables are what the launch files and jobs say.
  add_test(NAME launch_tables
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test/launch/launch_args_table.py ${CMAKE_CURRENT_SOURCE_DIR}/launch
            ${CMAKE_CURRENT_SOURCE_DIR}/README.md ${CMAKE_CURRENT_SOURCE_DIR}/src/ros)
  # A missing configuration file stops the launch (required jobs), nodelets and nodes.
  add_test(NAME launch_stops_on_bad_config
    COMMAND ${CATKIN_DEVEL_PREFIX}/env.sh /bin/bash ${CMAKE_CURRENT_SOURCE_DIR}/test/launch/bad_config_stops.sh ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(launch_stops_on_bad_config PROPERTIES TIMEOUT 180 RUN_SERIAL TRUE
    ENVIRONMENT "${SEAGEO_TEST_PATH}")
  # rviz under xvfb with the shipped config draws the replayed scene (screenshot kept).
  add_test(NAME rviz_screenshot
    COMMAND ${CATKIN_DEVEL_PREFIX}/env.sh /bin/bash ${CMAKE_CURRENT_SOURCE_DIR}/test/rviz/screenshot.sh
            $<TARGET_FILE:seageo> ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/rviz_screenshot)
  set_tests_properties(rviz_screenshot PROPERTIES TIMEOUT 180 RUN_SERIAL TRUE
    ENVIRONMENT "ROS_HOME=${CMAKE_BINARY_DIR}/ros_home;${SEAGEO_TEST_PATH}")
  # Every libFuzzer target for a short time (a clang build of its own in build/fuzz-build;
  # fuzz/run_fuzzers.sh SECONDS runs them for longer).
  add_test(NAME fuzz_smoke
    COMMAND /bin/bash ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run_fuzzers.sh 35 ${CMAKE_BINARY_DIR}/fuzz-build)
  set_tests_properties(fuzz_smoke PROPERTIES TIMEOUT 1200 ENVIRONMENT "${SEAGEO_TEST_PATH}")
  # The command line, end to end: exit codes, accounting, formats.
  add_test(NAME catkin_workspace_build
    COMMAND /bin/bash ${CMAKE_CURRENT_SOURCE_DIR}/test/catkin/build_in_workspace.sh ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(catkin_workspace_build PROPERTIES TIMEOUT 900)
  foreach(script process calibrate analyze faults locate tracks point klv)
    add_test(NAME cli_${script}
      COMMAND /bin/bash ${CMAKE_CURRENT_SOURCE_DIR}/test/cli/test_${script}.sh $<TARGET_FILE:seageo>
              ${CMAKE_CURRENT_SOURCE_DIR})
  endforeach()
  # seageo view on a folder of images and on a bag of them (the helper writes the bag).
  add_executable(make_image_bag EXCLUDE_FROM_ALL test/tools/make_image_bag.cpp)
  target_link_libraries(make_image_bag PRIVATE ${PROJECT_NAME}_bag opencv_imgcodecs)
  target_compile_options(make_image_bag PRIVATE ${SEAGEO_WARNINGS})
  add_dependencies(tests make_image_bag)
  add_test(NAME cli_view
    COMMAND /bin/bash ${CMAKE_CURRENT_SOURCE_DIR}/test/cli/test_view.sh $<TARGET_FILE:seageo>
            ${CMAKE_CURRENT_SOURCE_DIR} $<TARGET_FILE:make_image_bag>)
  # Every command on the bundled scenarios, byte-identical to test/golden/outputs.sha256.
  add_test(NAME golden_outputs
    COMMAND /bin/bash ${CMAKE_CURRENT_SOURCE_DIR}/test/golden/golden.sh $<TARGET_FILE:seageo> ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(golden_outputs PROPERTIES TIMEOUT 300 ENVIRONMENT "${SEAGEO_TEST_PATH}")
  # No function over 80 lines (issue 13): long ones are split into named phases.
  add_test(NAME function_length
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test/tools/function_length.py src include bench fuzz test
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  # The core's headers include only their own layer or the ones above (README "Layout").
  add_test(NAME include_layers
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test/tools/include_layers.py ${CMAKE_CURRENT_SOURCE_DIR}/include)
  # The field-fault corpus of issue 12 (test/faults/: made from a simulated flight).
  add_test(NAME field_faults
    COMMAND /bin/bash ${CMAKE_CURRENT_SOURCE_DIR}/test/faults/test_field_faults.sh $<TARGET_FILE:seageo>
            ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(field_faults PROPERTIES TIMEOUT 600 ENVIRONMENT "${SEAGEO_TEST_PATH}")
  add_test(NAME field_faults_paths_units_clocks
    COMMAND /bin/bash ${CMAKE_CURRENT_SOURCE_DIR}/test/faults/test_paths_units_clocks.sh $<TARGET_FILE:seageo>
            ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(field_faults_paths_units_clocks PROPERTIES TIMEOUT 600 ENVIRONMENT "${SEAGEO_TEST_PATH}")
endif()

install(TARGETS ${PROJECT_NAME}_core ${PROJECT_NAME}_bag ${PROJECT_NAME}_ros ${PROJECT_NAME}_nodelets seageo seageo_view pixel_viewer_node
  nodelet_loader config_guard ${SEAGEO_NODES}
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config data launch lcm rviz DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
# The plotting scripts seageo process runs; the other scripts/ are repository tools
# (set up, build, demo, sanitizers, benchmarks) and are not installed.
#catkin_lint: ignore uninstalled_script
install(PROGRAMS scripts/plot_results.py scripts/plot_heatmap.py DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(FILES scripts/plot_common.py DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

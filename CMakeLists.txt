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
# MPEG-TS demultiplexing of KLV data streams (MISB ST 0601 in full-motion video) and its video:
# the headers at build time, the libraries loaded at run time (io/libav.cpp).
pkg_check_modules(LIBAV REQUIRED libavformat libavcodec libavutil libswscale)
find_program(LCM_GEN lcm-gen REQUIRED)
# GEOS: polygon unions and differences of the area searched.
find_package(GEOS CONFIG REQUIRED)
# OpenSSL: Cursor-on-Target over TLS to TAK Server (io/cot_transport.cpp).
find_package(OpenSSL REQUIRED)
# dlib's optimal assignment (the Hungarian method, header only): the tracker's association.
find_path(DLIB_INCLUDE_DIR dlib/optimization/max_cost_assignment.h REQUIRED)
# (the library too: dlib's headers refer to its build-configuration check symbols, which an
# unoptimised build keeps)
find_library(DLIB_LIBRARY dlib REQUIRED)

# --- ROS messages (msg/) -----------------------------------------------------------
add_message_files(FILES
  InsSolution.msg PodState.msg TargetDetection.msg DetectionArray.msg
  TargetGeolocation.msg TargetGeolocationArray.msg LineOfSight.msg TargetTrack.msg TargetTrackArray.msg)
add_service_files(FILES LocatePixel.srv PointPod.srv)
generate_messages(DEPENDENCIES std_msgs)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core ${PROJECT_NAME}_geometry ${PROJECT_NAME}_estimation ${PROJECT_NAME}_io
    ${PROJECT_NAME}_reporting ${PROJECT_NAME}_app ${PROJECT_NAME}_bag ${PROJECT_NAME}_ros
  CATKIN_DEPENDS message_runtime std_msgs geometry_msgs sensor_msgs visualization_msgs diagnostic_msgs
    diagnostic_updater cv_bridge image_transport roscpp roscpp_serialization rosbag rosbag_storage roslz4 tf2 tf2_eigen tf2_ros nodelet pluginlib
  DEPENDS GeographicLib OpenCV BZip2
)

# Warnings are errors on our own targets only.
set(SEAGEO_WARNINGS -Wall -Wextra -Werror)
# Inline functions (Eigen's, the standard library's, ours) are not exported from each
# layer's library: fewer symbols for the dynamic linker to resolve at every start.
add_compile_options(-fvisibility-inlines-hidden)

# --- LCM types (lcm/*.lcm → C++ headers at build time) --------------------------
set(SEAGEO_LCM_TYPES ins_t pod_t gimbal3_t detections_t ranged_detections_t)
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

# --- the ROS-free layers (docs/architecture.md) ------------------------------------
# Each layer is a folder (include/sea_target_geolocation/LAYER/, src/LAYER/) and a shared
# library that links only the layers below it. The linker keeps the layering: a library
# built with --no-undefined must find every symbol it uses in what it links, so a call
# upwards does not link; test/tools/layers.py checks the includes (headers too).
option(SEAGEO_NO_UNDEFINED "Refuse undefined symbols in the layer libraries" ON)
foreach(layer core geometry estimation io reporting app)
  file(GLOB SEAGEO_${layer}_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${layer}/*.cpp)
endforeach()
# What every layer library shares: warnings as errors, --no-undefined.
function(seageo_layer_properties target)
  target_compile_options(${target} PRIVATE ${SEAGEO_WARNINGS})
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  if(SEAGEO_NO_UNDEFINED AND NOT SEAGEO_FUZZERS)
    target_link_options(${target} PRIVATE -Wl,--no-undefined)
  endif()
endfunction()

# values: numbers, text, statuses, poses, the configuration's types, recorded streams
add_library(${PROJECT_NAME}_core ${SEAGEO_core_SOURCES})
seageo_layer_properties(${PROJECT_NAME}_core)
# Our headers, for every layer above (each links core).
target_include_directories(${PROJECT_NAME}_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
# the math: frames, the chain, the ray and the surface, uncertainty, pointing, shapes
add_library(${PROJECT_NAME}_geometry ${SEAGEO_geometry_SOURCES})
target_link_libraries(${PROJECT_NAME}_geometry PUBLIC ${PROJECT_NAME}_core Eigen3::Eigen ${GeographicLib_LIBRARIES}
  opencv_core opencv_calib3d)
seageo_layer_properties(${PROJECT_NAME}_geometry)
# time and state: time matching, the pose timeline, the filters, the tracker, calibration
add_library(${PROJECT_NAME}_estimation ${SEAGEO_estimation_SOURCES})
target_link_libraries(${PROJECT_NAME}_estimation PUBLIC ${PROJECT_NAME}_geometry)
target_include_directories(${PROJECT_NAME}_estimation SYSTEM PRIVATE ${DLIB_INCLUDE_DIR})
target_link_libraries(${PROJECT_NAME}_estimation PRIVATE ${DLIB_LIBRARY})
seageo_layer_properties(${PROJECT_NAME}_estimation)
# files and messages: CSV, the YAML configuration, geoid grids, LCM, KLV, outputs
add_library(${PROJECT_NAME}_io ${SEAGEO_io_SOURCES})
target_link_libraries(${PROJECT_NAME}_io PUBLIC ${PROJECT_NAME}_estimation
  PRIVATE yaml-cpp PkgConfig::LCM ${CMAKE_DL_LIBS} OpenSSL::SSL)
seageo_layer_properties(${PROJECT_NAME}_io)
# libavformat's headers only: klv.cpp loads the library when a transport stream is met.
target_include_directories(${PROJECT_NAME}_io PRIVATE ${LIBAV_INCLUDE_DIRS})
# The generated LCM headers: used inside this package only (the codec, the bridge, tests).
#catkin_lint: ignore_once missing_directory external_interface_path
target_include_directories(${PROJECT_NAME}_io PUBLIC $<BUILD_INTERFACE:${SEAGEO_LCM_DIR}>)
add_dependencies(${PROJECT_NAME}_io ${PROJECT_NAME}_lcmtypes)
set_source_files_properties(src/io/lcm_codec.cpp PROPERTIES COMPILE_OPTIONS "${SEAGEO_LCM_COMPILE_OPTIONS}")
# what a run writes: the report, results, maps, track exports, plot data
add_library(${PROJECT_NAME}_reporting ${SEAGEO_reporting_SOURCES})
target_link_libraries(${PROJECT_NAME}_reporting PUBLIC ${PROJECT_NAME}_io opencv_imgproc)
# GEOS (its C API, the stable one) for the area searched's unions: reporting/coverage.h only.
target_link_libraries(${PROJECT_NAME}_reporting PRIVATE GEOS::geos_c)
seageo_layer_properties(${PROJECT_NAME}_reporting)
# what a command does: the pipeline, the simulator, the analyses
add_library(${PROJECT_NAME}_app ${SEAGEO_app_SOURCES})
target_link_libraries(${PROJECT_NAME}_app PUBLIC ${PROJECT_NAME}_reporting)
seageo_layer_properties(${PROJECT_NAME}_app)
set(SEAGEO_LAYERS core geometry estimation io reporting app)

# --- ROS messages ↔ core types, bags: all the command line needs of ROS ---------------
# Only rosbag_storage and the serialization: the command line loads ~60 fewer shared
# libraries than with the live layer (roscpp, tf2, image_transport), which cut its
# start-up from 0.15 s to ~0.05 s.
add_library(${PROJECT_NAME}_bag
  src/bag/bag_images.cpp
  src/bag/bag_io.cpp
  src/bag/conversions.cpp)
# (roslz4 and bzip2: the chunks of a bag read without its index, see bag_io.cpp)
target_link_libraries(${PROJECT_NAME}_bag PUBLIC ${PROJECT_NAME}_app ${rosbag_storage_LIBRARIES} ${roscpp_serialization_LIBRARIES}
  PRIVATE ${roslz4_LIBRARIES} BZip2::BZip2)
# ROS headers on the ROS targets only (the layers below include none). PUBLIC: the bag
# layer's headers include message headers, so what uses them needs the paths too.
#catkin_lint: ignore_once external_interface_path
target_include_directories(${PROJECT_NAME}_bag SYSTEM PUBLIC ${catkin_INCLUDE_DIRS})
target_compile_options(${PROJECT_NAME}_bag PRIVATE ${SEAGEO_WARNINGS})
add_dependencies(${PROJECT_NAME}_bag ${PROJECT_NAME}_generate_messages_cpp)

# --- ROS layer: the live jobs -------------------------------------------------------
file(GLOB SEAGEO_ROS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/ros/*.cpp)
add_library(${PROJECT_NAME}_ros ${SEAGEO_ROS_SOURCES})
target_link_libraries(${PROJECT_NAME}_ros PUBLIC ${PROJECT_NAME}_bag ${catkin_LIBRARIES})
target_compile_options(${PROJECT_NAME}_ros PRIVATE ${SEAGEO_WARNINGS})
add_dependencies(${PROJECT_NAME}_ros ${PROJECT_NAME}_generate_messages_cpp)

# --- nodelets and nodes (each only constructs its job class) ------------------------
add_library(${PROJECT_NAME}_nodelets src/nodelets/nodelets.cpp)
target_link_libraries(${PROJECT_NAME}_nodelets PRIVATE ${PROJECT_NAME}_ros)
target_compile_options(${PROJECT_NAME}_nodelets PRIVATE ${SEAGEO_WARNINGS})
set(SEAGEO_NODES lcm_bridge_node frame_chain_node attitude_filter_node geolocator_node image_overlay_node tracker_node
  standard_inputs_node cot_sender_node klv_bridge_node)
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
# What seageo and seageo_view share (the input options, child processes), compiled once.
add_library(seageo_cli_common STATIC src/cli/common.cpp src/cli/inputs.cpp src/cli/child_process.cpp)
target_link_libraries(seageo_cli_common PUBLIC ${PROJECT_NAME}_bag CLI11::CLI11)
target_compile_definitions(seageo_cli_common PRIVATE SEAGEO_SCRIPTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scripts")
target_compile_options(seageo_cli_common PRIVATE ${SEAGEO_WARNINGS})
set_target_properties(seageo_cli_common PROPERTIES POSITION_INDEPENDENT_CODE ON)
add_executable(seageo
  src/cli/seageo.cpp
  src/cli/analyze_command.cpp
  src/cli/calibrate_command.cpp
  src/cli/calibrate_flight.cpp
  src/cli/convert_command.cpp
  src/cli/locate_command.cpp
  src/cli/point_command.cpp
  src/cli/process_command.cpp
  src/cli/simulate_command.cpp
)
target_link_libraries(seageo PRIVATE seageo_cli_common)
target_compile_options(seageo PRIVATE ${SEAGEO_WARNINGS})
# `seageo view`, which seageo execs from beside itself (the GUI libraries load only then).
add_executable(seageo_view src/cli/view_main.cpp src/cli/view_command.cpp)
target_link_libraries(seageo_view PRIVATE seageo_cli_common opencv_imgcodecs opencv_highgui)
target_compile_options(seageo_view PRIVATE ${SEAGEO_WARNINGS})
add_dependencies(seageo seageo_view)
# Standalone builds put them at build/bin, where the README and the scripts look for
# seageo; in a catkin workspace they stay in devel/lib/<package> for rosrun.
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set_target_properties(seageo seageo_view PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endif()

# --- benchmarks (built with the tests, run only by bench/, not installed) ---------------------------
#catkin_lint: ignore uninstalled_target
# A benchmark: bench/NAME.cpp linked with LIBRARY, built into bin/.
function(seageo_bench name library)
  add_executable(${name} EXCLUDE_FROM_ALL bench/${name}.cpp)
  target_link_libraries(${name} PRIVATE ${library})
  target_compile_options(${name} PRIVATE ${SEAGEO_WARNINGS})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endfunction()
seageo_bench(bench_core ${PROJECT_NAME}_app)
seageo_bench(bench_tracker ${PROJECT_NAME}_estimation)
seageo_bench(bench_refraction ${PROJECT_NAME}_io)
# (the independent ray trace is the tests': test/unit/ray_trace.h)
target_include_directories(bench_refraction PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/test/unit)
seageo_bench(bench_flight_calibration ${PROJECT_NAME}_app)
target_compile_definitions(bench_flight_calibration PRIVATE SEAGEO_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config")
seageo_bench(bench_live ${PROJECT_NAME}_ros)
seageo_bench(bench_soak ${PROJECT_NAME}_ros)

# --- fuzzers (clang, libFuzzer; configure with -DSEAGEO_FUZZERS=ON: fuzz/run_fuzzers.sh) ---
option(SEAGEO_FUZZERS "Build the libFuzzer targets (needs clang)" OFF)
if(SEAGEO_FUZZERS)
  set(SEAGEO_SANITIZE -fsanitize=address,undefined -fno-sanitize-recover=all)
  foreach(layer ${SEAGEO_LAYERS})
    target_compile_options(${PROJECT_NAME}_${layer} PRIVATE -fsanitize=fuzzer-no-link ${SEAGEO_SANITIZE} -g)
    target_link_options(${PROJECT_NAME}_${layer} PUBLIC ${SEAGEO_SANITIZE})
  endforeach()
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
    target_link_libraries(${target} PRIVATE ${PROJECT_NAME}_io)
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
  # The unit tests: a file per unit in test/unit/LAYER/, one executable per layer.
  add_library(seageo_test_support STATIC test/unit/support.cpp)
  target_link_libraries(seageo_test_support PUBLIC ${PROJECT_NAME}_app GTest::gtest)
  target_compile_options(seageo_test_support PRIVATE ${SEAGEO_WARNINGS})
  target_compile_definitions(seageo_test_support PUBLIC
    SEAGEO_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/test/data"
    SEAGEO_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config")
  set_target_properties(seageo_test_support PROPERTIES EXCLUDE_FROM_ALL TRUE)
  foreach(layer core geometry estimation io reporting app)
    file(GLOB SEAGEO_UNIT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/unit/${layer}/test_*.cpp)
    list(FILTER SEAGEO_UNIT_SOURCES EXCLUDE REGEX "test_(lcm_udpm|cot_multicast)\\.cpp$")
    add_executable(unit_${layer} EXCLUDE_FROM_ALL ${SEAGEO_UNIT_SOURCES})
    target_link_libraries(unit_${layer} PRIVATE ${PROJECT_NAME}_${layer} seageo_test_support GTest::gtest_main)
    target_include_directories(unit_${layer} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/test/unit)
    target_compile_options(unit_${layer} PRIVATE ${SEAGEO_WARNINGS})
    add_dependencies(tests unit_${layer})
    gtest_discover_tests(unit_${layer} DISCOVERY_MODE PRE_TEST)
  endforeach()
  # PROJ's interpolation, to compare ours with; LCM's own providers and log writer.
  target_link_libraries(unit_io PRIVATE PkgConfig::PROJ PkgConfig::LCM OpenSSL::SSL)
  set_source_files_properties(test/unit/io/test_lcm_codec.cpp test/unit/io/test_lcm_log.cpp
    PROPERTIES COMPILE_OPTIONS "${SEAGEO_LCM_COMPILE_OPTIONS}")
  add_dependencies(tests seageo)
  # The benchmarks are built with the tests (not run): one that no longer compiles fails the suite.
  add_dependencies(tests bench_core bench_live bench_soak bench_refraction)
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
      target_link_libraries(${target} PRIVATE ${PROJECT_NAME}_io)
      target_compile_options(${target} PRIVATE ${SEAGEO_WARNINGS} ${SEAGEO_LCM_COMPILE_OPTIONS})
      add_dependencies(tests ${target})
    endforeach()
  endif()
  # LCM multicast, only inside a network namespace of its own.
  add_executable(test_lcm_udpm EXCLUDE_FROM_ALL test/unit/io/test_lcm_udpm.cpp)
  target_link_libraries(test_lcm_udpm PRIVATE ${PROJECT_NAME}_app PkgConfig::LCM GTest::gtest GTest::gtest_main)
  target_compile_options(test_lcm_udpm PRIVATE ${SEAGEO_WARNINGS} ${SEAGEO_LCM_COMPILE_OPTIONS})
  add_dependencies(tests test_lcm_udpm)
  add_test(NAME lcm_udpm_in_netns
    COMMAND /bin/bash ${CMAKE_CURRENT_SOURCE_DIR}/test/unit/io/test_lcm_udpm.sh $<TARGET_FILE:test_lcm_udpm>)
  set_tests_properties(lcm_udpm_in_netns PROPERTIES TIMEOUT 60 SKIP_RETURN_CODE 77)
  # CoT to TAK's multicast group, the same way (inside a namespace the test creates).
  add_executable(test_cot_multicast EXCLUDE_FROM_ALL test/unit/io/test_cot_multicast.cpp)
  target_link_libraries(test_cot_multicast PRIVATE ${PROJECT_NAME}_io GTest::gtest GTest::gtest_main)
  target_compile_options(test_cot_multicast PRIVATE ${SEAGEO_WARNINGS})
  add_dependencies(tests test_cot_multicast)
  add_test(NAME cot_multicast_in_netns
    COMMAND /bin/bash ${CMAKE_CURRENT_SOURCE_DIR}/test/unit/io/test_lcm_udpm.sh $<TARGET_FILE:test_cot_multicast>)
  set_tests_properties(cot_multicast_in_netns PROPERTIES TIMEOUT 60 SKIP_RETURN_CODE 77)
  add_test(NAME lcm_udpm_skips_without_namespaces
    COMMAND /bin/bash ${CMAKE_CURRENT_SOURCE_DIR}/test/unit/io/test_lcm_udpm_skip.sh ${CMAKE_CURRENT_SOURCE_DIR}/test/unit/io/test_lcm_udpm.sh)
  # ROS layer tests (no roscore needed).
  file(GLOB SEAGEO_UNIT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/unit/ros/test_*.cpp)
  add_executable(unit_ros EXCLUDE_FROM_ALL ${SEAGEO_UNIT_SOURCES})
  target_link_libraries(unit_ros PRIVATE ${PROJECT_NAME}_ros GTest::gtest GTest::gtest_main)
  target_compile_options(unit_ros PRIVATE ${SEAGEO_WARNINGS})
  add_dependencies(tests unit_ros)
  gtest_discover_tests(unit_ros DISCOVERY_MODE PRE_TEST)
  # rostest: the FrameChain nodelet in a manager publishes the TF tree the core agrees with.
  add_executable(test_frame_chain_node EXCLUDE_FROM_ALL test/rostest/test_frame_chain_node.cpp)
  target_link_libraries(test_frame_chain_node PRIVATE ${PROJECT_NAME}_ros GTest::gtest)
  target_compile_options(test_frame_chain_node PRIVATE ${SEAGEO_WARNINGS})
  add_dependencies(tests test_frame_chain_node ${PROJECT_NAME}_nodelets)
  # A camera for replayed flights: the simulator's picture of each image (rviz screenshot).
  add_executable(test_camera_node EXCLUDE_FROM_ALL test/rostest/test_camera_node.cpp)
  target_link_libraries(test_camera_node PRIVATE ${PROJECT_NAME}_ros)
  target_compile_options(test_camera_node PRIVATE ${SEAGEO_WARNINGS})
  add_dependencies(tests test_camera_node)
  # (Not --text: with it rostest exits 0 even when the test fails.)
  add_test(NAME rostest_frame_chain
    COMMAND ${CATKIN_DEVEL_PREFIX}/env.sh rostest ${CMAKE_CURRENT_SOURCE_DIR}/test/rostest/frame_chain.test)
  # The tests of a live graph run one at a time (RESOURCE_LOCK), beside the others: each
  # replay passes with both cores busy (they wait for the streams, not for the clock).
  set_tests_properties(rostest_frame_chain PROPERTIES TIMEOUT 120 RESOURCE_LOCK ros_graph
    ENVIRONMENT "ROS_HOME=${CMAKE_BINARY_DIR}/ros_home;${SEAGEO_TEST_PATH}")
  # rostest: the live jobs in one process (zero copy, LCM bridge, faults).
  add_executable(test_live_node EXCLUDE_FROM_ALL test/rostest/test_live_node.cpp)
  target_link_libraries(test_live_node PRIVATE ${PROJECT_NAME}_ros GTest::gtest)
  target_compile_options(test_live_node PRIVATE ${SEAGEO_WARNINGS} ${SEAGEO_LCM_COMPILE_OPTIONS})
  target_compile_definitions(test_live_node PRIVATE SEAGEO_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config")
  add_dependencies(tests test_live_node)
  add_test(NAME rostest_live
    COMMAND ${CATKIN_DEVEL_PREFIX}/env.sh rostest ${CMAKE_CURRENT_SOURCE_DIR}/test/rostest/live.test)
  set_tests_properties(rostest_live PROPERTIES TIMEOUT 180 RESOURCE_LOCK ros_graph
    ENVIRONMENT "ROS_HOME=${CMAKE_BINARY_DIR}/ros_home;${SEAGEO_TEST_PATH}")
  # rostest: a simulated bag replayed through launch/replay.launch equals seageo process.
  add_executable(test_replay_node EXCLUDE_FROM_ALL test/rostest/test_replay_node.cpp)
  target_link_libraries(test_replay_node PRIVATE ${PROJECT_NAME}_ros GTest::gtest)
  target_compile_options(test_replay_node PRIVATE ${SEAGEO_WARNINGS})
  add_dependencies(tests test_replay_node ${PROJECT_NAME}_nodelets ${SEAGEO_NODES} nodelet_loader config_guard)
  foreach(variant nodelet node filter outages outages_filter loop restart_frame_chain kill_geolocator kill_manager
                  per_image rough_sea ranged cot)
    add_test(NAME rostest_replay_${variant}
      COMMAND ${CATKIN_DEVEL_PREFIX}/env.sh /bin/bash ${CMAKE_CURRENT_SOURCE_DIR}/test/rostest/replay.sh
              $<TARGET_FILE:seageo> ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/replay_${variant} ${variant})
    set_tests_properties(rostest_replay_${variant} PROPERTIES TIMEOUT 240 RESOURCE_LOCK ros_graph
      ENVIRONMENT "ROS_HOME=${CMAKE_BINARY_DIR}/ros_home;${SEAGEO_TEST_PATH}")
  endforeach()
  # rostest: the KlvBridge on UDP 127.0.0.1 equals convert --klv (lost datagrams, a restart).
  add_test(NAME rostest_klv_bridge
    COMMAND ${CATKIN_DEVEL_PREFIX}/env.sh /bin/bash ${CMAKE_CURRENT_SOURCE_DIR}/test/rostest/klv_bridge.sh
            $<TARGET_FILE:seageo> ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/klv_bridge)
  set_tests_properties(rostest_klv_bridge PROPERTIES TIMEOUT 180 RESOURCE_LOCK ros_graph
    ENVIRONMENT "ROS_HOME=${CMAKE_BINARY_DIR}/ros_home;${SEAGEO_TEST_PATH}")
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
  # docs/ros.md's launch-argument and parameter tables are what the launch files and jobs say.
  add_test(NAME launch_tables
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test/launch/launch_args_table.py ${CMAKE_CURRENT_SOURCE_DIR}/launch
            ${CMAKE_CURRENT_SOURCE_DIR}/docs/ros.md ${CMAKE_CURRENT_SOURCE_DIR}/src/ros)
  # A missing configuration file stops the launch (required jobs), nodelets and nodes.
  add_test(NAME launch_stops_on_bad_config
    COMMAND ${CATKIN_DEVEL_PREFIX}/env.sh /bin/bash ${CMAKE_CURRENT_SOURCE_DIR}/test/launch/bad_config_stops.sh ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(launch_stops_on_bad_config PROPERTIES TIMEOUT 180 RESOURCE_LOCK ros_graph
    ENVIRONMENT "${SEAGEO_TEST_PATH}")
  # The shipped rviz window layout is the one rviz/window_state.py describes.
  add_test(NAME rviz_window_state
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/rviz/window_state.py --check ${CMAKE_CURRENT_SOURCE_DIR}/rviz/seageo.rviz)
  # rviz under xvfb with the shipped config draws the replayed scene (screenshot kept).
  add_test(NAME rviz_screenshot
    COMMAND ${CATKIN_DEVEL_PREFIX}/env.sh /bin/bash ${CMAKE_CURRENT_SOURCE_DIR}/test/rviz/screenshot.sh
            $<TARGET_FILE:seageo> ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/rviz_screenshot
            $<TARGET_FILE:test_camera_node>)
  set_tests_properties(rviz_screenshot PROPERTIES TIMEOUT 180 RUN_SERIAL TRUE
    ENVIRONMENT "ROS_HOME=${CMAKE_BINARY_DIR}/ros_home;${SEAGEO_TEST_PATH}")
  # Every libFuzzer target for a short time (a clang build of its own in build/fuzz-build;
  # fuzz/run_fuzzers.sh SECONDS runs them for longer).
  # A smoke run: the fuzzers build, replay every regression input and run briefly, two
  # at a time; campaigns (fuzz/campaigns.tsv, docs/reliability.md) are what find bugs.
  add_test(NAME fuzz_smoke
    COMMAND ${CMAKE_COMMAND} -E env JOBS=2 FUZZ_BUILD_TYPE=Debug /bin/bash ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run_fuzzers.sh 12
            ${CMAKE_BINARY_DIR}/fuzz-build)
  # COST: the two longest tests start first, beside the many short ones (ctest -j2
  # otherwise leaves them for last, one core idle while they run alone).
  set_tests_properties(fuzz_smoke PROPERTIES TIMEOUT 1200 COST 1000 ENVIRONMENT "${SEAGEO_TEST_PATH}")
  # The command line, end to end: exit codes, accounting, formats.
  add_test(NAME catkin_workspace_build
    COMMAND /bin/bash ${CMAKE_CURRENT_SOURCE_DIR}/test/catkin/build_in_workspace.sh ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(catkin_workspace_build PROPERTIES TIMEOUT 900 COST 2000)
  foreach(script process calibrate analyze faults locate tracks association point klv refraction
                 flight_calibration crew_tools)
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
  # The docs hold together: files they name exist, the rule table, no outside brief,
  # issue numbers or dates of work cited anywhere, a short README.
  add_test(NAME docs_check
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test/tools/docs_check.py ${CMAKE_CURRENT_SOURCE_DIR})
  # No function over 60 lines: long ones are split into named phases.
  add_test(NAME function_length
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test/tools/function_length.py src include bench fuzz test
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  # Each layer includes only itself and the layers below; libraries stay in their files.
  add_test(NAME layers
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test/tools/layers.py ${CMAKE_CURRENT_SOURCE_DIR})
  # The field-fault corpus (test/faults/: made from a simulated flight).
  add_test(NAME field_faults
    COMMAND /bin/bash ${CMAKE_CURRENT_SOURCE_DIR}/test/faults/test_field_faults.sh $<TARGET_FILE:seageo>
            ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(field_faults PROPERTIES TIMEOUT 600 ENVIRONMENT "${SEAGEO_TEST_PATH}")
  add_test(NAME field_faults_paths_units_clocks
    COMMAND /bin/bash ${CMAKE_CURRENT_SOURCE_DIR}/test/faults/test_paths_units_clocks.sh $<TARGET_FILE:seageo>
            ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(field_faults_paths_units_clocks PROPERTIES TIMEOUT 600 ENVIRONMENT "${SEAGEO_TEST_PATH}")
endif()

install(TARGETS ${PROJECT_NAME}_core ${PROJECT_NAME}_geometry ${PROJECT_NAME}_estimation ${PROJECT_NAME}_io
  ${PROJECT_NAME}_reporting ${PROJECT_NAME}_app ${PROJECT_NAME}_bag ${PROJECT_NAME}_ros ${PROJECT_NAME}_nodelets seageo seageo_view pixel_viewer_node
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

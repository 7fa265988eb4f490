# The rosdep keys of package.xml that are not ROS packages, with the Debian 12 packages
# they resolve to — the same keys and packages as rosdistro's rosdep/base.yaml and
# rosdep/python.yaml (github.com/ros/rosdistro). test/tools/rosdep_lint.sh builds a
# rosdep database from this file alone (no network) and runs catkin_lint against it, so
# a key rosdep would not resolve fails the tests; it also checks that every package
# named here is in scripts/install_deps.sh.
bzip2:
  debian: [libbz2-dev]
cli11:
  debian: [libcli11-dev]
eigen:
  debian: [libeigen3-dev]
geographiclib:
  debian: [libgeographiclib-dev]
gdal-bin:
  debian: [gdal-bin]
gtest:
  debian: [libgtest-dev]
libavcodec-dev:
  debian: [libavcodec-dev]
libavformat-dev:
  debian: [libavformat-dev]
libavutil-dev:
  debian: [libavutil-dev]
libdlib-dev:
  debian: [libdlib-dev]
libgeos-dev:
  debian: [libgeos-dev]
liblcm-dev:
  debian: [liblcm-dev]
libssl-dev:
  debian: [libssl-dev]
libswscale-dev:
  debian: [libswscale-dev]
libxml2-utils:
  debian: [libxml2-utils]
libopencv-dev:
  debian: [libopencv-dev]
proj:
  debian: [libproj-dev]
python3-matplotlib:
  debian: [python3-matplotlib]
python3-numpy:
  debian: [python3-numpy]
xvfb:
  debian: [xvfb]
yaml-cpp:
  debian: [libyaml-cpp-dev]
python3-pil:
  debian: [python3-pil]

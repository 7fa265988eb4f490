#!/usr/bin/env bash
# catkin_lint --strict with a rosdep database, so that a dependency key rosdep does not
# resolve is an error (without a database catkin_lint ignores unknown keys). The
# database is built here, offline, from rosdep/keys.yaml alone (ROS packages are known
# from the installed ROS); every Debian package it names must be in install_deps.sh.
# Usage: rosdep_lint.sh SOURCE_DIR
set -euo pipefail
export PATH=/usr/bin:/bin:$PATH
src=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/sources.list.d"
echo "yaml file://$src/rosdep/keys.yaml" >"$work/sources.list.d/10-sea_target_geolocation.list"
# rosdep update also reads a rosdistro index: an empty local one keeps it offline.
printf '%%YAML 1.1\n---\ntype: index\nversion: 4\ndistributions: {}\n' >"$work/index.yaml"
export ROSDEP_SOURCE_PATH=$work/sources.list.d ROSDEP_CACHE_PATH=$work/ros_home/rosdep
export ROSDISTRO_INDEX_URL=file://$work/index.yaml ROS_HOME=$work/ros_home ROS_DISTRO=debian
rosdep update >"$work/update.log" 2>&1 || { cat "$work/update.log"; exit 1; }

# 1. every key of package.xml resolves on this system (catkin_lint: "unknown package").
catkin_lint --strict "$src"

# 2. every package the keys resolve to is installed by the project's own script.
status=0
for key in $(sed -n 's/^\([a-z0-9][a-z0-9._-]*\):$/\1/p' "$src/rosdep/keys.yaml"); do
  for pkg in $(rosdep resolve "$key" 2>/dev/null | grep -v '^#'); do
    if ! grep -Eq "(^|[[:space:]])$pkg([[:space:]]|$)" "$src/scripts/install_deps.sh"; then
      echo "rosdep key $key → $pkg: not in scripts/install_deps.sh"; status=1
    fi
  done
done
# 3. and the lint did run with the database (a key that does not exist must fail it).
mkdir -p "$work/probe"
sed 's|<depend>eigen</depend>|<depend>eigen</depend><depend>no-such-rosdep-key</depend>|' "$src/package.xml" >"$work/probe/package.xml"
cp "$src/CMakeLists.txt" "$work/probe/"
probe=$(catkin_lint --strict "$work/probe" 2>&1 || true)
if echo "$probe" | grep -q "unknown package 'no-such-rosdep-key'"; then
  echo "rosdep lint: ok (unknown keys are errors)"
else
  echo "$probe" | tail -n 5; echo "rosdep lint: catkin_lint did not use the database"; status=1
fi
exit $status

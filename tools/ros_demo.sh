#!/usr/bin/env bash
# The ROS part of `make demo`: the shipped frames as a TUM bag, played lockstep through
# mapper.launch (the mapper nodelet on the depth images), the map saved through the
# mapper's service, and an rviz screenshot (virtual screen unless DISPLAY is set).
# Usage: ros_demo.sh DEVEL_DIR TUM_FOLDER OUT_DIR
set -euo pipefail
devel=$1 tum=$2 out=$3
source "$(dirname "$0")/own_ros_master.sh" "$devel" "$out"

echo "== tum_to_bag: the shipped frames as a bag with the TUM layout"
rosrun polyhedral_exploration tum_to_bag "$tum" "$out/fr1_xyz.bag" 2> /dev/null
roslaunch -p "$port" polyhedral_exploration mapper.launch > "$out/mapper.log" 2>&1 &
launch=$!
trap 'kill $launch 2> /dev/null; wait $launch 2> /dev/null || true' EXIT
/usr/bin/python3 -c 'import rosgraph, sys, time
deadline = time.time() + 30
while not rosgraph.is_master_online():
    if time.time() > deadline: sys.exit("ros_demo: the ROS master did not start")
    time.sleep(0.2)'
echo "== play_tum: lockstep through the mapper nodelet"
rosrun polyhedral_exploration play_tum "$out/fr1_xyz.bag" --stats "$out/ros_stats.jsonl" \
  --summary "$out/ros_summary.json" --save-map "$out/ros_map.ply"
echo "== rviz_screenshot: the map as rviz shows it (obstacles white, frontiers red, the path)"
rosrun polyhedral_exploration rviz_screenshot "$out/rviz.png"
echo "wrote $out/ros_map.ply, $out/ros_stats.jsonl, $out/ros_summary.json and $out/rviz.png"

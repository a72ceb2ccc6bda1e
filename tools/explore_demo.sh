#!/usr/bin/env bash
# The exploration part of `make demo`: a small procedural room explored in simulation
# (explore_sim.launch), the map measured against the room's observable surface, and an rviz
# screenshot of the explored map with the exploration config (virtual screen unless DISPLAY is set).
# Usage: explore_demo.sh DEVEL_DIR OUT_DIR
set -euo pipefail
devel=$1 out=$2
source "$(dirname "$0")/own_ros_master.sh" "$devel" "$out"

echo "== make_scene: a 3.5 x 4.1 m room with furniture (seed 3)"
rosrun polyhedral_exploration make_scene "$out/room.ply" --layout rooms --size 1 1 --seed 3 > /dev/null
read -r start bounds < <(/usr/bin/python3 -c 'import json, sys
info = json.load(open(sys.argv[1]))
print(",".join("%.4f" % v for v in info["start"]), ",".join("%.4f" % v for v in info["bounds"]))' \
  "$out/room.json")
start=${start//,/ } bounds=${bounds//,/ }
echo "== explore_sim.launch: the simulated Kinect on a robot, the mapper, the exploration loop"
roslaunch -p "$port" polyhedral_exploration explore_sim.launch scene:="$out/room.ply" \
  start:="$start" bounds:="$bounds" output:="$out/run" time_limit:=300 > "$out/explore.log" 2>&1
grep -h "explore: " "$out/explore.log" | sed 's/^\[[^]]*\] \[[^]]*\]: //' | tail -n 1
[ -s "$out/run/exploration.json" ] || { echo "explore_demo: no exploration.json; see $out/explore.log"; exit 1; }
echo "== observable_surface + evaluate_map: the map against what the camera could observe"
rosrun polyhedral_exploration observable_surface --scene "$out/room.ply" --bounds "$bounds" \
  --start "${start% *}" --output "$out/truth.ply"
rosrun polyhedral_exploration evaluate_map --map "$out/run/map.ply" --ground-truth "$out/truth.ply" \
  --output "$out/run/eval.json"
echo "== rviz_screenshot: the explored map (config/exploration.rviz)"
roslaunch -p "$port" polyhedral_exploration mapper.launch planner:=false > "$out/mapper.log" 2>&1 &
launch=$!
trap 'kill $launch 2> /dev/null; wait $launch 2> /dev/null || true' EXIT
/usr/bin/python3 -c 'import rospy, sys
from polyhedral_exploration.srv import LoadMap
rospy.init_node("explore_demo", anonymous=True)
rospy.wait_for_service("/mapper/load_map", timeout=60)
answer = rospy.ServiceProxy("/mapper/load_map", LoadMap)(sys.argv[1])
sys.exit(0 if answer.success else "explore_demo: " + answer.message)' "$out/run/map.ply"
rosrun polyhedral_exploration rviz_screenshot "$out/exploration.png" \
  --config "$(rospack find polyhedral_exploration)/config/exploration.rviz"
echo "wrote $out/run/ (exploration.json, map.ply, trajectory.txt, progress.png, eval.json) and $out/exploration.png"

# Sourced by the demo scripts: ROS's environment from a devel folder, with a ROS master of our
# own on a free port, so that a running ROS graph is never touched.
# Usage: source own_ros_master.sh DEVEL_DIR OUT_DIR   (sets $port; logs under OUT_DIR/ros_home)
export PATH=/usr/bin:$PATH
set +u
source "$1/setup.bash"
set -u
mkdir -p "$2"
export ROS_HOME="$2/ros_home"
port=$(/usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("", 0)); print(s.getsockname()[1])')
export ROS_MASTER_URI=http://localhost:$port

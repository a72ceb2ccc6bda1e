<?xml version="1.0"?>
<package format="3">
  <name>polyhedral_exploration</name>
  <version>0.1.0</version>
  <description>
    Exploration of an unknown 3D environment with a polyhedral map: depth frames become
    closed polyhedra of observed free space with typed faces (obstacle or frontier), unioned
    into a world map, on which a planner finds the nearest reachable frontier.
  </description>
  <maintainer email="dev@example.com">polyhedral_exploration developers</maintainer>
  <license>GPL-3.0-or-later</license>
  <url type="website">https://github.com/polyhedral-exploration/polyhedral_exploration</url>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>

  <depend>eigen</depend>
  <depend>cgal</depend>
  <depend>libpng-dev</depend>
  <depend>libembree-dev</depend>
  <depend>octomap</depend>
  <depend>dynamic_reconfigure</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>rosgraph_msgs</depend>
  <depend>roscpp</depend>
  <depend>sensor_msgs</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>tf2_msgs</depend>
  <depend>tf2_ros</depend>
  <depend>visualization_msgs</depend>

  <exec_depend>genpy</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-pil</exec_depend>
  <exec_depend>python3-rospkg</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-tqdm</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>rviz</exec_depend>

  <test_depend>depth_image_proc</test_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>roslib</test_depend>
  <test_depend>roslaunch</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>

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

  <depend>eigen</depend>
  <depend>cgal</depend>
  <depend>libpng-dev</depend>

  <test_depend>rosunit</test_depend>
</package>

<!-- Closed-loop exploration in simulation: the simulated Kinect on a robot in a scene mesh
     (kinect.launch driver:=sim), the mapper (the same nodelet that maps real Kinect data) and the
     exploration loop, which ends the launch when it ends (complete, time_limit or stuck).
       roslaunch polyhedral_exploration explore_sim.launch scene:=FILE start:="x y z yaw"
         bounds:="xmin ymin zmin xmax ymax zmax" output:=DIR time_limit:=S rviz:=true
         evaluate:=true (the completion ratio against simulated time: evaluation.* in DIR)
         mapper:=octomap (the voxel baseline: Yamauchi's frontiers on an OctoMap OcTree) -->
<launch>
  <arg name="scene" doc="the scene mesh (PLY, OBJ or STL; metres, z up)"/>
  <arg name="start" default="0 0 1 0" doc="the robot's start: x y z (m) yaw (deg)"/>
  <arg name="bounds" doc="exploration bounds: xmin ymin zmin xmax ymax zmax (m)"/>
  <arg name="output" default="" doc="folder for exploration.json, map.ply, trajectory.txt, ..."/>
  <arg name="time_limit" default="900" doc="simulated seconds"/>
  <arg name="rviz" default="false"/>
  <arg name="seed" default="1" doc="of the simulated Kinect's noise"/>
  <arg name="ground_plane" default="true"/>
  <arg name="evaluate" default="false"
       doc="measure the map against the scene while it explores (evaluate_live)"/>
  <arg name="ground_truth" default=""
       doc="with evaluate: observable_surface's samples of the scene; empty: made at the start"/>
  <arg name="evaluate_period" default="10" doc="simulated seconds between measurements"/>
  <arg name="mapper" default="polyhedral" doc="polyhedral, or octomap (the voxel baseline)"/>
  <arg name="resolution" default="0.05" doc="mapper:=octomap: metres, edge of the voxels"/>
  <arg name="octomap" value="$(eval mapper == 'octomap')"/>

  <include file="$(find polyhedral_exploration)/launch/kinect.launch">
    <arg name="driver" value="sim"/>
    <arg name="scene" value="$(arg scene)"/>
    <arg name="start" value="$(arg start)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="ground_plane" value="$(arg ground_plane)"/>
    <arg name="planner" value="false"/>
    <arg name="mapper" value="$(arg mapper)"/>
    <arg name="resolution" value="$(arg resolution)"/>
    <arg name="extra_params" value="$(find polyhedral_exploration)/config/explore.yaml"/>
    <arg name="lockstep_ready" value="[/explore/ready]"/>
  </include>

  <node pkg="polyhedral_exploration" type="explore" name="explore" output="screen"
        required="true">
    <param name="bounds" value="$(arg bounds)"/>
    <param name="time_limit_s" value="$(arg time_limit)"/>
    <param name="output" value="$(arg output)"/>
    <param if="$(arg octomap)" name="frontier_goals" value="/frontier_goals"/>
    <param if="$(arg octomap)" name="map_file" value="map.bt"/>
  </node>

  <node if="$(arg evaluate)" pkg="polyhedral_exploration" type="evaluate_live"
        name="evaluate_live" output="screen" required="true">
    <param name="scene" value="$(arg scene)"/>
    <param name="start" value="$(arg start)"/>
    <param name="bounds" value="$(arg bounds)"/>
    <param name="ground_truth" value="$(arg ground_truth)"/>
    <param name="period_s" value="$(arg evaluate_period)"/>
    <param if="$(arg octomap)" name="surface_points" value="/octomap_point_cloud_centers"/>
    <param name="output" value="$(arg output)"/>
  </node>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find polyhedral_exploration)/config/exploration.rviz"/>
</launch>

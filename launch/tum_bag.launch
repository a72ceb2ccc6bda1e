<!-- A TUM RGB-D bag through the mapping pipeline, lockstep (no frame dropped):
       roslaunch polyhedral_exploration tum_bag.launch bag:=/path/to/rgbd_dataset.bag rviz:=true
     The launch ends when the bag is played. -->
<launch>
  <arg name="bag" doc="a bag made by tum_to_bag, or a real TUM bag (bz2 is fine)"/>
  <arg name="rviz" default="false"/>
  <arg name="rate" default="0" doc="0: lockstep; else free-running at this multiple of real time"/>
  <arg name="planner" default="true"/>
  <arg name="player_args" default="" doc="more play_tum switches (--stats, --save-map, ...)"/>

  <include file="$(find polyhedral_exploration)/launch/mapper.launch">
    <arg name="planner" value="$(arg planner)"/>
  </include>

  <node pkg="polyhedral_exploration" type="play_tum" name="play_tum" output="screen"
        required="true" args="$(arg bag) --rate $(arg rate) --shutdown $(arg player_args)"/>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find polyhedral_exploration)/config/polyhedral_exploration.rviz"/>
</launch>

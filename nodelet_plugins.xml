<library path="lib/libpolyhedral_exploration_nodelets">
  <class name="polyhedral_exploration/mapper" type="polyhedral_exploration::MapperNodelet"
         base_class_type="nodelet::Nodelet">
    <description>
      Organized depth clouds with TF -> scan polyhedra -> the world map (union of observed free
      space, faces typed obstacle or frontier) -> a path to the nearest reachable frontier.
    </description>
  </class>
</library>

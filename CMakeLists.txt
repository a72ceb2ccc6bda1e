cmake_minimum_required(VERSION 3.16)
project(polyhedral_exploration)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra)

find_package(catkin REQUIRED COMPONENTS
  dynamic_reconfigure geometry_msgs message_generation nav_msgs nodelet pluginlib roscpp rosgraph_msgs sensor_msgs std_msgs std_srvs
  tf2_msgs tf2_ros visualization_msgs)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(CGAL REQUIRED)
find_package(PNG REQUIRED)
find_package(embree 3 REQUIRED)
find_package(octomap REQUIRED)

catkin_python_setup()
add_message_files(FILES LoopReady.msg MapEvaluation.msg PolyhedralMap.msg RobotStatus.msg
  ScanStats.msg)
add_service_files(FILES LoadMap.srv MeasureMap.srv PlanPath.srv SaveMap.srv)
generate_messages(DEPENDENCIES geometry_msgs nav_msgs std_msgs)
generate_dynamic_reconfigure_options(cfg/Mapper.cfg)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core ${PROJECT_NAME}_sim ${PROJECT_NAME}_octomap ${PROJECT_NAME}_nodelets
  CATKIN_DEPENDS
    dynamic_reconfigure geometry_msgs message_runtime nav_msgs nodelet pluginlib roscpp rosgraph_msgs sensor_msgs std_msgs std_srvs
    tf2_msgs tf2_ros visualization_msgs
  DEPENDS CGAL EIGEN3 OCTOMAP PNG
)

include_directories(include)

# ---- ROS-free core: Eigen, CGAL, libpng; never ROS ------------------------------------------------
add_library(${PROJECT_NAME}_core
  src/core/atomic_file.cpp
  src/core/block_form.cpp
  src/core/block_operations.cpp
  src/core/block_simplification.cpp
  src/core/box_clipping.cpp
  src/core/contribution.cpp
  src/core/deadline.cpp
  src/core/depth_image.cpp
  src/core/depth_png.cpp
  src/core/depth_refit.cpp
  src/core/edge_flipping.cpp
  src/core/flat_block_coarsening.cpp
  src/core/frame_memory.cpp
  src/core/free_space_geometry.cpp
  src/core/grid_mesh.cpp
  src/core/grid_reducer_order.cpp
  src/core/grid_reducer_removal.cpp
  src/core/hole_triangulation.cpp
  src/core/lzf.cpp
  src/core/map_io.cpp
  src/core/keyframe_rule.cpp
  src/core/map_measures.cpp
  src/core/mapping_pipeline.cpp
  src/core/mesh_reduction.cpp
  src/core/mesh_validation.cpp
  src/core/observed_retyping.cpp
  src/core/path_planner.cpp
  src/core/pcd_io.cpp
  src/core/pinhole_intrinsics.cpp
  src/core/ply_io.cpp
  src/core/polyhedron.cpp
  src/core/rigid_pose.cpp
  src/core/rounding_repair.cpp
  src/core/scan_grid.cpp
  src/core/scan_to_polyhedron.cpp
  src/core/surface_distance.cpp
  src/core/triangle_crossing.cpp
  src/core/tum_dataset.cpp
  src/core/typed_surface_mesh.cpp
  src/core/value_check.cpp
  src/core/vertex_welding.cpp
  src/core/view_pyramid.cpp
  src/core/world_map.cpp
  src/core/world_map_queries.cpp
)
target_link_libraries(${PROJECT_NAME}_core PUBLIC Eigen3::Eigen CGAL::CGAL PNG::PNG)
set_target_properties(${PROJECT_NAME}_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

# ---- simulation, ROS-free: scene meshes, a Kinect rendered by ray casting (Embree), a robot ------
add_library(${PROJECT_NAME}_sim
  src/core/sim/claimed_free_space.cpp
  src/core/sim/depth_camera.cpp
  src/core/sim/holonomic_robot.cpp
  src/core/sim/observability.cpp
  src/core/sim/ray_caster.cpp
  src/core/sim/scene_mesh.cpp
)
target_link_libraries(${PROJECT_NAME}_sim PUBLIC ${PROJECT_NAME}_core embree)
set_target_properties(${PROJECT_NAME}_sim PROPERTIES POSITION_INDEPENDENT_CODE ON)

# ---- the voxel baseline, ROS-free: depth frames into an OctoMap OcTree ---------------------------
add_library(${PROJECT_NAME}_octomap src/core/octomap_insertion.cpp src/core/octomap_tree.cpp
  src/core/voxel_grid.cpp src/core/voxel_planner.cpp)
target_include_directories(${PROJECT_NAME}_octomap SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_octomap PUBLIC ${PROJECT_NAME}_core ${OCTOMAP_LIBRARIES})
set_target_properties(${PROJECT_NAME}_octomap PROPERTIES POSITION_INDEPENDENT_CODE ON)

# ---- command-line tools -----------------------------------------------------------------------------
add_library(${PROJECT_NAME}_tools STATIC
  src/tools/map_options.cpp src/tools/planner_options.cpp src/tools/scan_options.cpp)
target_link_libraries(${PROJECT_NAME}_tools PUBLIC ${PROJECT_NAME}_core)
set_target_properties(${PROJECT_NAME}_tools PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_executable(scan_to_polyhedron src/tools/scan_to_polyhedron_main.cpp)
target_link_libraries(scan_to_polyhedron ${PROJECT_NAME}_tools)

add_executable(build_map src/tools/build_map_main.cpp)
target_link_libraries(build_map ${PROJECT_NAME}_tools)

add_executable(plan_path src/tools/plan_path_main.cpp)
target_link_libraries(plan_path ${PROJECT_NAME}_tools)

add_executable(observable_surface src/tools/observable_surface_main.cpp)
target_link_libraries(observable_surface ${PROJECT_NAME}_tools ${PROJECT_NAME}_sim)

add_executable(render_frames src/tools/render_frames_main.cpp)
target_link_libraries(render_frames ${PROJECT_NAME}_tools ${PROJECT_NAME}_sim)

add_executable(octomap_frames src/tools/octomap_frames_main.cpp)
target_link_libraries(octomap_frames ${PROJECT_NAME}_tools ${PROJECT_NAME}_octomap)

add_executable(claimed_free_space src/tools/claimed_free_space_main.cpp)
target_link_libraries(claimed_free_space ${PROJECT_NAME}_tools ${PROJECT_NAME}_sim
  ${PROJECT_NAME}_octomap)

add_executable(heldout_eval src/tools/heldout_eval_main.cpp)
target_link_libraries(heldout_eval ${PROJECT_NAME}_tools ${PROJECT_NAME}_octomap)

# ---- ROS: the mapper nodelet (conversions, parameters, TF, publishing) -------------------------
# What both mappers' ROS sides share: conversions, parameters, a frame's header and pose.
add_library(${PROJECT_NAME}_ros_common STATIC
  src/ros/mapper_parameters.cpp src/ros/ros_conversions.cpp src/ros/frame_input.cpp)
target_include_directories(${PROJECT_NAME}_ros_common SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_ros_common PUBLIC ${PROJECT_NAME}_tools ${catkin_LIBRARIES})
set_target_properties(${PROJECT_NAME}_ros_common PROPERTIES POSITION_INDEPENDENT_CODE ON)
add_dependencies(${PROJECT_NAME}_ros_common ${PROJECT_NAME}_generate_messages_cpp)

add_library(${PROJECT_NAME}_nodelets src/ros/mapper_nodelet.cpp)
target_include_directories(${PROJECT_NAME}_nodelets SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_nodelets PUBLIC ${PROJECT_NAME}_ros_common)
add_dependencies(${PROJECT_NAME}_nodelets ${PROJECT_NAME}_generate_messages_cpp
  ${PROJECT_NAME}_gencfg)

# ---- ROS: the OctoMap baseline's mapper (the same frames and services, Yamauchi's frontiers) ---
add_executable(octomap_mapper
  src/ros/octomap_mapper_node.cpp src/ros/octomap_mapper_parameters.cpp)
target_include_directories(octomap_mapper SYSTEM PRIVATE ${catkin_INCLUDE_DIRS} ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(octomap_mapper ${PROJECT_NAME}_ros_common ${PROJECT_NAME}_octomap)
add_dependencies(octomap_mapper ${PROJECT_NAME}_generate_messages_cpp)

# ---- ROS: the simulator (a robot with a Kinect in a scene mesh, on simulated time) ------------
add_executable(simulator src/ros/simulator_node.cpp)
target_include_directories(simulator SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(simulator ${PROJECT_NAME}_sim ${catkin_LIBRARIES})
add_dependencies(simulator ${PROJECT_NAME}_generate_messages_cpp)

# ---- benchmarks (not tests) ----------------------------------------------------------------------
add_executable(reduction_bench bench/reduction_bench.cpp)
target_link_libraries(reduction_bench ${PROJECT_NAME}_tools)
add_executable(planner_bench bench/planner_bench.cpp)
target_link_libraries(planner_bench ${PROJECT_NAME}_tools)

# ---- install ------------------------------------------------------------------------------------
install(TARGETS ${PROJECT_NAME}_core ${PROJECT_NAME}_nodelets ${PROJECT_NAME}_octomap ${PROJECT_NAME}_sim
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS build_map claimed_free_space heldout_eval observable_surface octomap_frames octomap_mapper plan_path planner_bench reduction_bench
  render_frames scan_to_polyhedron simulator
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/
  DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY config launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
catkin_install_python(PROGRAMS scripts/evaluate_live scripts/evaluate_map scripts/explore
  scripts/make_scene scripts/play_tum scripts/rviz_screenshot scripts/tum_to_bag
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# ---- tests -------------------------------------------------------------------------------------
if(CATKIN_ENABLE_TESTING)
  # The shipped Kinect frames live beside the repository, in ../shared (resolve the workspace
  # symlink first).
  get_filename_component(PE_REPO_ROOT "${PROJECT_SOURCE_DIR}" REALPATH)
  set(PE_TUM_DIR "${PE_REPO_ROOT}/../shared/data/tum/rgbd_dataset_freiburg1_xyz")
  catkin_add_gtest(test_core
    test/core/test_main.cpp
    test/core/test_config_files.cpp
    test/core/test_contribution.cpp
    test/core/test_indexed_min_heap.cpp
    test/core/test_hole_triangulation.cpp
    test/core/test_scan_grid.cpp
    test/core/test_grid_mesh.cpp
    test/core/test_edge_flipping.cpp
    test/core/test_flat_block_coarsening.cpp
    test/core/test_mesh_reduction.cpp
    test/core/test_scan_polyhedron.cpp
    test/core/test_mesh_validation.cpp
    test/core/test_io.cpp
    test/core/test_frame_memory.cpp
    test/core/test_tum_frames.cpp
    test/core/test_rounding_repair.cpp
    test/core/test_block_simplification.cpp
    test/core/test_box_clipping.cpp
    test/core/test_triangle_crossing.cpp
    test/core/test_vertex_welding.cpp
    test/core/test_view_pyramid.cpp
    test/core/test_block_grid.cpp
    test/core/test_world_map.cpp
    test/core/test_mapping_pipeline.cpp
    test/core/test_world_map_io.cpp
    test/core/test_world_map_tum.cpp
    test/core/test_path_planner.cpp
    test/core/test_sim.cpp
    test/core/test_octomap_insertion.cpp
    test/core/test_octomap_tools.cpp
    test/core/test_claimed_free_space.cpp
    test/core/test_voxel_planner.cpp
  )
  target_link_libraries(test_core ${PROJECT_NAME}_core ${PROJECT_NAME}_sim ${PROJECT_NAME}_octomap
    ${PROJECT_NAME}_tools)
  target_compile_definitions(test_core PRIVATE
    PE_TUM_DIR="${PE_TUM_DIR}"
    PE_SCENES_DIR="${PE_REPO_ROOT}/../shared/data/scenes"
    PE_CONFIG_DIR="${PE_REPO_ROOT}/config"
    PE_CFG_DIR="${PE_REPO_ROOT}/cfg"
    PE_SCAN_TO_POLYHEDRON="$<TARGET_FILE:scan_to_polyhedron>"
    PE_PLAN_PATH="$<TARGET_FILE:plan_path>"
    PE_BUILD_MAP="$<TARGET_FILE:build_map>"
    PE_OCTOMAP_FRAMES="$<TARGET_FILE:octomap_frames>"
    PE_HELDOUT_EVAL="$<TARGET_FILE:heldout_eval>"
    PE_CLAIMED_FREE_SPACE="$<TARGET_FILE:claimed_free_space>")
  add_dependencies(test_core scan_to_polyhedron plan_path build_map octomap_frames heldout_eval
    claimed_free_space)

  # Fuzz tests of the readers and the pipeline's inputs (bounded: a minute or two); the binary
  # counts its heap (heap_meter.cpp replaces operator new).
  catkin_add_gtest(test_fuzz
    test/core/test_main.cpp
    test/core/test_fuzz_inputs.cpp
    test/core/test_fuzz_tools.cpp
    test/common/heap_meter.cpp
  )
  target_link_libraries(test_fuzz ${PROJECT_NAME}_core)
  target_compile_definitions(test_fuzz PRIVATE
    PE_TUM_DIR="${PE_TUM_DIR}"
    PE_SCAN_TO_POLYHEDRON="$<TARGET_FILE:scan_to_polyhedron>"
    PE_BUILD_MAP="$<TARGET_FILE:build_map>")
  add_dependencies(test_fuzz scan_to_polyhedron build_map)

  # ROS: the pipeline on the shipped frames (tum_to_bag, lockstep playback) and bad input; the
  # launch files.
  find_package(rostest REQUIRED)
  find_package(roslaunch REQUIRED)
  add_rostest(test/ros/mapper_pipeline.test ARGS tum_folder:=${PE_TUM_DIR}
    DEPENDENCIES ${PROJECT_NAME}_nodelets)
  add_rostest(test/ros/fuzz_inputs.test ARGS tum_folder:=${PE_TUM_DIR}
    DEPENDENCIES ${PROJECT_NAME}_nodelets build_map)
  add_rostest(test/ros/rviz_screenshot.test ARGS tum_folder:=${PE_TUM_DIR}
    DEPENDENCIES ${PROJECT_NAME}_nodelets build_map)
  add_rostest(test/ros/evaluation_markers.test)
  # pytest: the Python readers of TUM folders and bags, tum_to_bag's all-or-nothing output, the
  # exploration loop's logic, the evaluation's figures.
  catkin_run_tests_target(pytest python pytest-python.xml
    COMMAND "/usr/bin/python3 -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/test/python --junitxml=${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pytest-python.xml"
    DEPENDENCIES ${PROJECT_NAME}_generate_messages_py)
  # pytest: explore_sim.launch run as a user runs it (its own master): a small room explored by
  # each mapper, and its bad arguments.
  catkin_run_tests_target(pytest sim pytest-sim.xml
    COMMAND "/usr/bin/python3 -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/test/sim --junitxml=${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pytest-sim.xml"
    DEPENDENCIES ${PROJECT_NAME}_generate_messages_py ${PROJECT_NAME}_nodelets simulator
      octomap_mapper
      observable_surface)
  roslaunch_add_file_check(launch/mapper.launch)
  roslaunch_add_file_check(launch/octomap_mapper.launch)
  roslaunch_add_file_check(launch/kinect.launch)
  roslaunch_add_file_check(launch/tum_bag.launch bag:=none.bag)
  roslaunch_add_file_check(launch/explore_sim.launch scene:=none.ply bounds:=none)
endif()

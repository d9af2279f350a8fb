# Unit tests, one file per library concept (tests/<concept>_test.cpp), discovered by CTest.
# To add one: create tests/foo_test.cpp and add `foo` to the list below.
include(GoogleTest)

set(mocap_tests
  bezier piecewise_bezier arc_length closest_point camera motion_graph motion interpolate csv atomic_file c3d trc
  vicon_csv bvh noise isotonic local_quadratic segment_path refine_path merge_segments fit fit_targets displacement graph_edit
  path_edit edit_list manipulation clean fill plot rotation_path rotation_motion fit_rotation
  sample_take tool safety labels fill_harness fill_targets space_time
  point_kind quantum point_tool spike layers utf8 limits output_files view view_tool remove_samples
  euler forward_kinematics retime bvh_edit rotation_view bvh_plot bvh_rotations
  inverse_kinematics skeleton_edit bvh_ik drawing_plugin batch_reuse edit_bounds
  edit_bounds_tool round_trip_bounds records swap)
# The tests with one test per real capture file (tests/capture_params.h), so that `ctest -j`
# spreads the real-data work: listed when CTest runs, so that the list is the folder's then.
set(mocap_capture_file_tests clean fit swap)
foreach(name IN LISTS mocap_tests)
  add_executable(${name}_test ${name}_test.cpp)
  target_link_libraries(${name}_test PRIVATE mocap::mocap GTest::gtest_main)
  target_compile_definitions(${name}_test PRIVATE
    MOCAP_SOURCE_DIR="${PROJECT_SOURCE_DIR}" MOCAP_BIN_DIR="${PROJECT_BINARY_DIR}/bin")
  set_target_properties(${name}_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  if(name IN_LIST mocap_capture_file_tests)
    gtest_discover_tests(${name}_test DISCOVERY_TIMEOUT 60 DISCOVERY_MODE PRE_TEST)
  else()
    gtest_discover_tests(${name}_test DISCOVERY_TIMEOUT 60)
  endif()
endforeach()
add_dependencies(tool_test mocap_tool)
target_link_libraries(edit_bounds_test PRIVATE mocap_jobs)  # the edit path of `mocap edit`
add_dependencies(edit_bounds_tool_test mocap_tool)
target_link_libraries(tool_test PRIVATE nlohmann_json::nlohmann_json fmt::fmt)
add_dependencies(safety_test mocap_tool)
add_dependencies(labels_test mocap_tool)
target_link_libraries(labels_test PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(point_tool_test mocap_tool)
add_dependencies(bvh_edit_test mocap_tool)
add_dependencies(bvh_plot_test mocap_tool)
target_link_libraries(bvh_plot_test PRIVATE mocap::plot)
add_dependencies(bvh_rotations_test mocap_tool)
target_link_libraries(bvh_rotations_test PRIVATE nlohmann_json::nlohmann_json TBB::tbb)
add_dependencies(bvh_ik_test mocap_tool)
add_dependencies(drawing_plugin_test mocap_tool)
add_dependencies(batch_reuse_test mocap_tool)
target_link_libraries(batch_reuse_test PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(round_trip_bounds_test mocap_tool)
target_link_libraries(bvh_ik_test PRIVATE nlohmann_json::nlohmann_json)
target_link_libraries(point_tool_test PRIVATE nlohmann_json::nlohmann_json)
target_link_libraries(safety_test PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(sample_take_test generate_sample_take)
add_dependencies(space_time_test mocap_tool)
target_link_libraries(space_time_test PRIVATE nlohmann_json::nlohmann_json)
target_link_libraries(clean_test PRIVATE TBB::tbb)  # runs a cleanup on one thread
# The gap-fill harness (also built into bench/fill_bench).
target_link_libraries(fill_harness_test PRIVATE mocap_testkit)
target_link_libraries(fill_targets_test PRIVATE mocap_testkit)
target_link_libraries(spike_test PRIVATE mocap_testkit)
target_link_libraries(swap_test PRIVATE mocap_testkit)
add_dependencies(swap_test mocap_tool)
target_link_libraries(remove_samples_test PRIVATE mocap_testkit mocap_plots)

# The installed package works from another CMake project: install into a scratch prefix,
# then configure, build and run tests/consumer against it.
add_test(NAME install.find_package_from_another_project
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/consume.cmake)

# White-box tests of the library's internal helpers see its private headers.
target_include_directories(local_quadratic_test PRIVATE ${PROJECT_SOURCE_DIR}/libmocap/src)
target_include_directories(quantum_test PRIVATE ${PROJECT_SOURCE_DIR}/libmocap/src)
target_link_libraries(plot_test PRIVATE mocap::plot)
target_link_libraries(rotation_view_test PRIVATE mocap::plot)
target_link_libraries(records_test PRIVATE mocap::plot)
# The viewer's library (tools/view/), and `mocap view` run headless.
target_link_libraries(view_test PRIVATE mocap_view)
add_dependencies(view_tool_test mocap_tool)
target_link_libraries(view_tool_test PRIVATE nlohmann_json::nlohmann_json mocap::plot opencv_imgcodecs)

# The README's Slurm job array run for real on a one-node cluster of this machine
# (tests/slurm/farm_test.sh: skips, exit 77, where Slurm cannot run unless
# MOCAP_REQUIRE_SLURM=1). Alone, since its shards use both cores.
add_test(NAME slurm.farm
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/farm_test.sh $<TARGET_FILE:mocap_tool>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm.farm PROPERTIES LABELS slurm SKIP_RETURN_CODE 77 RUN_SERIAL TRUE
                                           TIMEOUT 900)

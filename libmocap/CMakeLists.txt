# The mocap library: layers curve -> motion -> take/io -> fit (see docs/design.md, "Layout").
add_library(mocap
  src/status.cpp
  src/curve/arc_length.cpp
  src/curve/closest_point.cpp
  src/scene/camera.cpp
  src/motion/motion_path.cpp
  src/motion/motion_graph.cpp
  src/motion/motion.cpp
  src/motion/resample.cpp
  src/skeleton/rotation_path.cpp
  src/skeleton/rotation_motion.cpp
  src/take/take.cpp
  src/take/labels.cpp
  src/take/limits.cpp
  src/take/resample_linear.cpp
  src/io/atomic_file.cpp
  src/io/output_files.cpp
  src/io/temporary_file.cpp
  src/io/utf8.cpp
  src/io/csv.cpp
  src/io/csv_columns.cpp
  src/io/take_file.cpp
  src/io/trc.cpp
  src/io/bvh.cpp
  src/io/vicon_csv.cpp
  src/io/c3d/parameters.cpp
  src/io/c3d/point_kinds.cpp
  src/io/c3d/read.cpp
  src/io/c3d/write.cpp
  src/take/c3d_record.cpp
  src/skeleton/euler.cpp
  src/skeleton/skeleton.cpp
  src/skeleton/pose.cpp
  src/skeleton/forward_kinematics.cpp
  src/skeleton/retime.cpp
  src/skeleton/inverse_kinematics.cpp
  src/fit/interpolate.cpp
  src/fit/noise.cpp
  src/fit/isotonic.cpp
  src/fit/local_quadratic.cpp
  src/fit/projection.cpp
  src/fit/segment_path.cpp
  src/fit/refine_path.cpp
  src/fit/merge_segments.cpp
  src/fit/fit_graph.cpp
  src/fit/outliers.cpp
  src/fit/fit.cpp
  src/fit/rotation_noise.cpp
  src/fit/rotation_spikes.cpp
  src/fit/fit_rotation.cpp
  src/edit/smoothest.cpp
  src/edit/displacement.cpp
  src/edit/graph_edit.cpp
  src/edit/rotation_edit.cpp
  src/edit/path_edit.cpp
  src/edit/time_warp.cpp
  src/edit/edit_list.cpp
  src/edit/edit_bounds.cpp
  src/edit/manipulation.cpp
  src/clean/body_model.cpp
  src/clean/body_repair.cpp
  src/clean/bvh_rotations.cpp
  src/edit/skeleton_edit.cpp
  src/clean/clean.cpp
  src/clean/fill.cpp
  src/clean/pca_fill.cpp
  src/clean/swaps.cpp
  src/clean/track_jumps.cpp
  src/document/remove_samples.cpp

)
add_library(mocap::mocap ALIAS mocap)
target_compile_features(mocap PUBLIC cxx_std_17)
target_include_directories(mocap
  PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE
    ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(mocap PUBLIC Eigen3::Eigen PRIVATE Ceres::ceres TBB::tbb)
target_compile_options(mocap PRIVATE -Wall -Wextra -Wpedantic)
set_target_properties(mocap PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Install and export, so that another project can find_package(mocap).
include(CMakePackageConfigHelpers)
install(TARGETS mocap EXPORT mocapTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/mocap DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} PATTERN "plot" EXCLUDE)
set(config_dir ${CMAKE_INSTALL_LIBDIR}/cmake/mocap)
install(EXPORT mocapTargets NAMESPACE mocap:: DESTINATION ${config_dir})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/mocapConfig.cmake.in
  ${PROJECT_BINARY_DIR}/mocapConfig.cmake INSTALL_DESTINATION ${config_dir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/mocapConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/mocapConfig.cmake ${PROJECT_BINARY_DIR}/mocapConfigVersion.cmake
  DESTINATION ${config_dir})

# The plotting layer (OpenCV): its own library, so that the core needs no OpenCV. Used by
# the tool's drawing plugin, the Python module and the tests; not installed. Its views
# (plot/view.h: the projections, which know no OpenCV) are a library of their own, which
# the program itself links to check --view without loading OpenCV.
add_library(mocap_plot_view STATIC src/plot/view.cpp)
add_library(mocap::plot_view ALIAS mocap_plot_view)
target_link_libraries(mocap_plot_view PUBLIC mocap)
target_include_directories(mocap_plot_view PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_options(mocap_plot_view PRIVATE -Wall -Wextra -Wpedantic)
set_target_properties(mocap_plot_view PROPERTIES POSITION_INDEPENDENT_CODE ON)

find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
add_library(mocap_plot
  src/plot/chart.cpp
  src/plot/path_view.cpp
  src/plot/graph_view.cpp
  src/plot/residual_view.cpp
  src/plot/gap_map.cpp
  src/plot/skeleton_view.cpp
  src/plot/rotation_view.cpp
)
add_library(mocap::plot ALIAS mocap_plot)
target_link_libraries(mocap_plot PUBLIC mocap mocap_plot_view opencv_core opencv_imgproc PRIVATE opencv_imgcodecs)
target_include_directories(mocap_plot PUBLIC ${OpenCV_INCLUDE_DIRS})
target_compile_options(mocap_plot PRIVATE -Wall -Wextra -Wpedantic)

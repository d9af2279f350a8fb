# The mocap command-line program: build/bin/mocap. It composes library calls and holds no
# algorithm; each subcommand lives in its own file. The jobs several subcommands share (one
# take's cleanup, a take's picture set) are a small static library, which the benchmarks
# use too.
# The tool's malloc set-up (huge pages), which the benchmarks share.
add_library(mocap_huge_pages INTERFACE)
target_include_directories(mocap_huge_pages INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/common)

add_library(mocap_jobs STATIC
  mocap/batch_job.cpp
  mocap/batch_takes.cpp
  mocap/bvh_edit.cpp
  mocap/clean_job.cpp
  mocap/clean_options.cpp
  mocap/cli_checks.cpp
  mocap/edit_job.cpp
  mocap/edit_json.cpp
  mocap/fit_flags.cpp
  mocap/fit_json.cpp
  mocap/json_text.cpp
  mocap/output_plan.cpp
  mocap/plots.cpp
  mocap/point_kinds.cpp
  mocap/read_options.cpp
  mocap/resample_job.cpp
  mocap/run_guard.cpp
  mocap/take_info.cpp
)
target_include_directories(mocap_jobs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/mocap)
target_link_libraries(mocap_jobs PUBLIC mocap::mocap mocap::plot fmt::fmt nlohmann_json::nlohmann_json CLI11::CLI11
                      TBB::tbb)
target_compile_options(mocap_jobs PRIVATE -Wall -Wextra)
# Position-independent, as the core library is: the Python module links the jobs and the
# plotting layer into a shared object, and the tool links the very same objects.
set_target_properties(mocap_jobs mocap_plot PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The interactive editor behind `mocap view` (tools/view/): its document, events and script
# player, renderer, controller and window, one concept per file, on the plot layer. The
# window is OpenCV highgui's (Qt in Debian's build).
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs highgui)
add_library(mocap_view STATIC
  view/controller.cpp
  view/document.cpp
  view/drags.cpp
  view/event_script.cpp
  view/fit_findings.cpp
  view/orbit_camera.cpp
  view/range_bars.cpp
  view/render_panel.cpp
  view/render_scene.cpp
  view/renderer.cpp
  view/state_json.cpp
  view/viewer_state.cpp
  view/window.cpp
)
target_include_directories(mocap_view PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/view)
target_link_libraries(mocap_view PUBLIC mocap_jobs mocap::plot opencv_imgcodecs opencv_highgui)
target_compile_options(mocap_view PRIVATE -Wall -Wextra)

add_executable(mocap_tool
  mocap/main.cpp
  mocap/command_info.cpp
  mocap/command_convert.cpp
  mocap/command_fit.cpp
  mocap/command_resample.cpp
  mocap/command_edit.cpp
  mocap/command_clean.cpp
  mocap/command_batch.cpp
  mocap/command_plot.cpp
  mocap/command_view.cpp
)
set_target_properties(mocap_tool PROPERTIES OUTPUT_NAME mocap)
target_link_libraries(mocap_tool PRIVATE mocap_view mocap_jobs mocap_huge_pages CLI11::CLI11 TBB::tbb)
target_compile_options(mocap_tool PRIVATE -Wall -Wextra)
install(TARGETS mocap_tool RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

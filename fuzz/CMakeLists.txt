# libFuzzer targets, one per reader (clang; see scripts/fuzz.sh). The library is compiled with
# -fsanitize=fuzzer-no-link,address,undefined through CMAKE_CXX_FLAGS by that script.
foreach(name c3d trc bvh csv)
  add_executable(${name}_fuzz ${name}_fuzz.cpp)
  target_link_libraries(${name}_fuzz PRIVATE mocap::mocap)
  target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
endforeach()

# The edit-list, manifest and cleanup-option parsers of the mocap program (tools/mocap), built
# from their sources so that the fuzz build needs neither OpenCV nor CLI11.
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
set(tool_dir ${PROJECT_SOURCE_DIR}/tools/mocap)
add_executable(json_fuzz json_fuzz.cpp ${tool_dir}/edit_json.cpp ${tool_dir}/batch_takes.cpp ${tool_dir}/json_text.cpp
  ${tool_dir}/clean_options.cpp ${tool_dir}/point_kinds.cpp)
target_include_directories(json_fuzz PRIVATE ${tool_dir})
target_link_libraries(json_fuzz PRIVATE mocap::mocap fmt::fmt nlohmann_json::nlohmann_json)
target_link_options(json_fuzz PRIVATE -fsanitize=fuzzer)

# mocap view's event-script parser (tools/view/event_script.cpp), from its source: the
# viewer's window and OpenCV are not needed.
add_executable(script_fuzz script_fuzz.cpp ${PROJECT_SOURCE_DIR}/tools/view/event_script.cpp)
target_include_directories(script_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/tools/view)
target_link_libraries(script_fuzz PRIVATE mocap::mocap fmt::fmt)
target_link_options(script_fuzz PRIVATE -fsanitize=fuzzer)

# mocap view driven headless: a script parsed, then its events run through the viewer's
# controller on a generated take (drags, undo, time scale drags, saves) and the outputs made
# in memory through `mocap edit`'s functions (view_drive_fuzz.cpp). From the sources of
# tools/view (all but the window, which needs highgui) and of the edit jobs.
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
set(view_dir ${PROJECT_SOURCE_DIR}/tools/view)
add_executable(view_drive_fuzz view_drive_fuzz.cpp
  ${view_dir}/controller.cpp ${view_dir}/document.cpp ${view_dir}/drags.cpp
  ${view_dir}/edited_output.cpp ${view_dir}/event_script.cpp ${view_dir}/fit_findings.cpp
  ${view_dir}/orbit_camera.cpp ${view_dir}/range_bars.cpp ${view_dir}/render_panel.cpp
  ${view_dir}/render_scene.cpp ${view_dir}/renderer.cpp ${view_dir}/viewer_state.cpp
  ${tool_dir}/bvh_edit.cpp ${tool_dir}/edit_job.cpp ${tool_dir}/edit_json.cpp
  ${tool_dir}/json_text.cpp ${tool_dir}/point_kinds.cpp)
target_include_directories(view_drive_fuzz PRIVATE ${view_dir} ${tool_dir})
target_link_libraries(view_drive_fuzz PRIVATE mocap::mocap mocap::plot fmt::fmt
                      nlohmann_json::nlohmann_json opencv_core opencv_imgproc)
target_link_options(view_drive_fuzz PRIVATE -fsanitize=fuzzer)

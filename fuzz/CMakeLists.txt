# libFuzzer targets (clang; see scripts/fuzz.sh), one per reader and parser, and one that
# applies edit lists to takes. The fuzzers and the library they call are instrumented for
# libFuzzer's coverage here (-fsanitize=fuzzer-no-link, only for them: the library's own
# flags come from CMAKE_CXX_FLAGS, e.g. -fsanitize=address,undefined by scripts/sanitize.sh,
# so the unit tests of the same build link the instrumented library without libFuzzer's
# main). Every target added below links libFuzzer (-fsanitize=fuzzer).
add_compile_options(-fsanitize=fuzzer-no-link)
add_link_options(-fsanitize=fuzzer)
target_compile_options(mocap PRIVATE -fsanitize=fuzzer-no-link)

foreach(name c3d trc bvh csv)
  add_executable(${name}_fuzz ${name}_fuzz.cpp)
  target_link_libraries(${name}_fuzz PRIVATE mocap::mocap)
endforeach()

# The edit-list, manifest and cleanup-option parsers of the mocap program (tools/mocap), built
# from their sources so that the fuzz build needs neither OpenCV nor CLI11.
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
set(tool_dir ${PROJECT_SOURCE_DIR}/tools/mocap)
add_executable(json_fuzz json_fuzz.cpp ${tool_dir}/edit_json.cpp ${tool_dir}/fit_markers.cpp ${tool_dir}/batch_takes.cpp ${tool_dir}/json_text.cpp
  ${tool_dir}/clean_options.cpp ${tool_dir}/point_kinds.cpp)
target_include_directories(json_fuzz PRIVATE ${tool_dir})
target_link_libraries(json_fuzz PRIVATE mocap::mocap fmt::fmt nlohmann_json::nlohmann_json)

# Edit lists applied to takes as `mocap edit` applies them: the edit job's sources
# (tools/mocap/edit_list_job.cpp, edit_job.cpp, bvh_edit.cpp and the edit list's reader).
add_executable(edit_apply_fuzz edit_apply_fuzz.cpp ${tool_dir}/edit_list_job.cpp ${tool_dir}/capture_detail.cpp
  ${tool_dir}/edit_job.cpp ${tool_dir}/bvh_edit.cpp
  ${tool_dir}/edit_json.cpp ${tool_dir}/fit_markers.cpp ${tool_dir}/json_text.cpp ${tool_dir}/point_kinds.cpp)
target_include_directories(edit_apply_fuzz PRIVATE ${tool_dir})
target_link_libraries(edit_apply_fuzz PRIVATE mocap::mocap fmt::fmt nlohmann_json::nlohmann_json TBB::tbb)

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
  ${tool_dir}/bvh_edit.cpp ${tool_dir}/edit_job.cpp ${tool_dir}/edit_list_job.cpp ${tool_dir}/capture_detail.cpp
  ${tool_dir}/edit_json.cpp ${tool_dir}/fit_markers.cpp ${tool_dir}/json_text.cpp ${tool_dir}/point_kinds.cpp)
target_include_directories(view_drive_fuzz PRIVATE ${view_dir} ${tool_dir})
target_link_libraries(view_drive_fuzz PRIVATE mocap::mocap mocap::plot fmt::fmt
                      nlohmann_json::nlohmann_json opencv_core opencv_imgproc)
target_link_options(view_drive_fuzz PRIVATE -fsanitize=fuzzer)

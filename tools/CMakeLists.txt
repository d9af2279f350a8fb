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
  mocap/capture_detail.cpp
  mocap/clean_job.cpp
  mocap/clean_options.cpp
  mocap/cli_checks.cpp
  mocap/number_checks.cpp
  mocap/edit_job.cpp
  mocap/edit_list_job.cpp
  mocap/edit_json.cpp
  mocap/fit_flags.cpp
  mocap/fit_json.cpp
  mocap/fit_markers.cpp
  mocap/input_record.cpp
  mocap/json_text.cpp
  mocap/output_plan.cpp
  mocap/plot_request.cpp
  mocap/point_kinds.cpp
  mocap/read_options.cpp
  mocap/resample_job.cpp
  mocap/run_guard.cpp
  mocap/take_info.cpp
)
target_include_directories(mocap_jobs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/mocap)
target_link_libraries(mocap_jobs PUBLIC mocap::mocap mocap::plot_view fmt::fmt nlohmann_json::nlohmann_json
                      CLI11::CLI11 TBB::tbb)
target_compile_options(mocap_jobs PRIVATE -Wall -Wextra)
# The jobs call plots.h's drawing (WritePlots, WriteIndexPage, DrawingAvailable) and know no
# OpenCV: what they draw with is linked beside them. mocap_plots is the drawing itself (the
# Python module, the tests, the benchmarks and the plugin link it); build/bin/mocap instead
# has drawing_loader.cpp, which opens the plugin below on first use (mocap/drawing.h).
add_library(mocap_plots STATIC mocap/plots.cpp)
target_link_libraries(mocap_plots PUBLIC mocap_jobs mocap::plot PRIVATE opencv_imgcodecs)
target_compile_options(mocap_plots PRIVATE -Wall -Wextra)
# Position-independent, as the core library is: the Python module and the drawing plugin
# link the jobs and the plotting layer into shared objects.
set_target_properties(mocap_jobs mocap_plots mocap_plot PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The interactive editor behind `mocap view` (tools/view/): its document, events and script
# player, renderer, controller and window, one concept per file, on the plot layer, and the
# command's run (view_command.cpp). The window is OpenCV highgui's (Qt in Debian's build).
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs highgui)
add_library(mocap_view STATIC
  view/controller.cpp
  view/document.cpp
  view/drags.cpp
  view/edited_output.cpp
  view/event_script.cpp
  view/fit_findings.cpp
  view/orbit_camera.cpp
  view/range_bars.cpp
  view/render_panel.cpp
  view/render_scene.cpp
  view/renderer.cpp
  view/state_json.cpp
  view/view_command.cpp
  view/viewer_state.cpp
  view/window.cpp
)
target_include_directories(mocap_view PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/view)
target_link_libraries(mocap_view PUBLIC mocap_plots mocap::plot opencv_imgcodecs opencv_highgui)
target_compile_options(mocap_view PRIVATE -Wall -Wextra)
set_target_properties(mocap_view PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The drawing plugin, mocap_drawing.so: the picture set and the viewer with OpenCV, opened by
# build/bin/mocap only when a command draws. It lives in lib/mocap beside bin/ (build tree
# and install alike), where the program looks for it. Only its entry function is exported
# (drawing_plugin.map).
file(RELATIVE_PATH mocap_drawing_dir ${CMAKE_INSTALL_FULL_BINDIR}
     ${CMAKE_INSTALL_FULL_LIBDIR}/mocap)
add_library(mocap_drawing MODULE mocap/drawing_plugin.cpp)
target_link_libraries(mocap_drawing PRIVATE mocap_view mocap_plots)
# The version script keeps every other symbol local (the copies of the static libraries
# and the C++ templates alike), whatever the linker or LTO; --exclude-libs says the same
# for the archives to linkers that read it. Unresolved symbols are an error at link time,
# except in sanitizer builds, whose runtime clang links only into the program.
target_link_options(mocap_drawing PRIVATE
  -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/mocap/drawing_plugin.map -Wl,--exclude-libs,ALL)
set_property(TARGET mocap_drawing APPEND PROPERTY LINK_DEPENDS
             ${CMAKE_CURRENT_SOURCE_DIR}/mocap/drawing_plugin.map)
if(NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  target_link_options(mocap_drawing PRIVATE -Wl,--no-undefined)
endif()
set_target_properties(mocap_drawing PROPERTIES
  PREFIX "" OUTPUT_NAME mocap_drawing CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/${mocap_drawing_dir})
target_compile_options(mocap_drawing PRIVATE -Wall -Wextra)
install(TARGETS mocap_drawing LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/mocap)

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
  mocap/drawing_loader.cpp
  mocap/drawing_plugin_check.cpp
)
set_target_properties(mocap_tool PROPERTIES OUTPUT_NAME mocap)
target_compile_definitions(mocap_tool PRIVATE MOCAP_DRAWING_PLUGIN_DIR="${mocap_drawing_dir}")
# No library the program does not call is loaded (ldd lists what is left; docs/benchmarks.md).
target_link_options(mocap_tool PRIVATE -Wl,--as-needed)
target_link_libraries(mocap_tool PRIVATE mocap_jobs mocap_huge_pages CLI11::CLI11 TBB::tbb
                      ${CMAKE_DL_LIBS})
target_compile_options(mocap_tool PRIVATE -Wall -Wextra)
# Building the program builds its plugin: the commands that draw need both.
add_dependencies(mocap_tool mocap_drawing)
install(TARGETS mocap_tool RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

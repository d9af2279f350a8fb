# The mocap command-line program: build/bin/mocap. It composes library calls and holds no
# algorithm; each subcommand lives in its own file.
add_executable(mocap_tool
  mocap/main.cpp
  mocap/command_info.cpp
  mocap/command_convert.cpp
  mocap/command_fit.cpp
  mocap/command_resample.cpp
  mocap/command_edit.cpp
  mocap/command_clean.cpp
  mocap/clean_job.cpp
  mocap/command_batch.cpp
  mocap/command_plot.cpp
  mocap/plots.cpp
)
set_target_properties(mocap_tool PROPERTIES OUTPUT_NAME mocap)
target_link_libraries(mocap_tool PRIVATE mocap::mocap CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json TBB::tbb mocap::plot)
target_compile_options(mocap_tool PRIVATE -Wall -Wextra)
install(TARGETS mocap_tool RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

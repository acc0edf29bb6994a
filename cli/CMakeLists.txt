add_executable(agingshear
  main.cpp
  common.cpp
  demo.cpp
  aging_commands.cpp
  pt_commands.cpp
  stack_commands.cpp
  md_commands.cpp
  md_protocol.cpp
  md_ratestep.cpp
  md_slow_drive.cpp
  md_stop.cpp
  md_events.cpp
  md_flowcurve.cpp
  md_ratemap.cpp
  md_movie.cpp
  compare_commands.cpp
  events_commands.cpp)
target_link_libraries(agingshear PRIVATE aging core pt_model layer_stack md compare events
  CLI11::CLI11 agingshear_warnings)
# The executable lands in build/agingshear, where the README and other tools look for it.
set_target_properties(agingshear PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

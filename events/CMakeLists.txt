# events: the event catalogue of stress traces (stress drops above a measured noise floor), for
# the traces of every tier. Links core only; includes no tier.
add_library(events
  src/noise_floor.cpp
  src/catalogue.cpp
  src/trace_reader.cpp
  src/config.cpp)
target_include_directories(events PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(events PUBLIC core PRIVATE agingshear_warnings)

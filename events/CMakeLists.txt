# events: the event catalogue of stress traces (stress drops above a measured noise floor), for
# the traces of every tier, and their statistics (sizes, Omori, waiting times). Links core and
# GSL; includes no tier.
add_library(events
  src/noise_floor.cpp
  src/catalogue.cpp
  src/trace_reader.cpp
  src/config.cpp
  src/size_stats.cpp
  src/omori.cpp
  src/waiting.cpp
  src/ratestate.cpp)
target_include_directories(events PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(events PUBLIC core PRIVATE GSL::gsl agingshear_warnings)

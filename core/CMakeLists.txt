add_library(core
  src/block_stats.cpp
  src/config.cpp
  src/csv.cpp
  src/growing_csv.cpp
  src/steady_state.cpp
  src/atomic_file.cpp
  src/run_info.cpp
  src/progress.cpp
  src/plot.cpp
  src/rng.cpp
  src/signals.cpp
  src/threads.cpp
  src/validate.cpp)
target_include_directories(core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(core
  PUBLIC tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json
  PRIVATE agingshear_warnings)
if(AGINGSHEAR_OPENMP)
  target_link_libraries(core PUBLIC OpenMP::OpenMP_CXX)
endif()
target_compile_definitions(core PRIVATE
  AGINGSHEAR_VERSION="${PROJECT_VERSION}"
  AGINGSHEAR_GIT_REV="${AGINGSHEAR_GIT_REV}"
  AGINGSHEAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

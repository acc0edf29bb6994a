# md: tier 3, 2D soft-disk molecular dynamics with contact aging under Lees-Edwards shear.
add_library(md
  src/engine.cpp
  src/neighbour_list.cpp
  src/pair_kernel.cpp
  src/pair_kernel_avx512.cpp
  src/drift.cpp
  src/force_pass.cpp
  src/integrator.cpp
  src/analysis.cpp
  src/state_io.cpp
  src/io.cpp
  src/protocols.cpp
  src/schedule.cpp
  src/profile.cpp
  src/ratestep.cpp
  src/slow_drive.cpp
  src/frames.cpp
  src/stop.cpp
  src/shear_output.cpp
  src/flowcurve.cpp
  src/flowcurve_sweep.cpp
  src/ratemap.cpp
  src/movie.cpp
  src/config.cpp)
target_include_directories(md PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(md PUBLIC aging core PRIVATE agingshear_warnings)
if(AGINGSHEAR_OPENMP)
  target_link_libraries(md PUBLIC OpenMP::OpenMP_CXX)
endif()
# The force loop is the hot path: -O3, no errno on sqrt and no FP traps (lets the branch-free
# pair loop vectorise; neither changes a result), no FMA contraction; no
# -march=native and no -ffast-math, so the binary runs on any x86-64 and results are exact).
if(CMAKE_BUILD_TYPE STREQUAL "Release" OR CMAKE_BUILD_TYPE STREQUAL "RelWithDebInfo")
  target_compile_options(md PRIVATE -O3 -fno-math-errno -fno-trapping-math -ffp-contract=off)
endif()

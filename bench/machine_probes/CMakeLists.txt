# bench/machine_probes: probes of the (virtual) machine the MD benchmarks ran on, not of the
# code; see README.md here. Built with -DAGINGSHEAR_BENCHMARKS=ON into build/bench/machine_probes/.
find_package(Threads REQUIRED)
add_executable(md_pingpong md_pingpong.cpp)
target_link_libraries(md_pingpong PRIVATE Threads::Threads agingshear_warnings)
add_executable(md_cpu_gaps md_cpu_gaps.cpp)
target_link_libraries(md_cpu_gaps PRIVATE Threads::Threads agingshear_warnings)
add_executable(md_two_engines md_two_engines.cpp)
target_link_libraries(md_two_engines PRIVATE md Threads::Threads agingshear_warnings)

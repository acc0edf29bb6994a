# bench/stack: tier-2 micro-benchmarks (Google Benchmark). Run: build/bench/stack/stack_bench
#   Newton solve: PeriodicTridiagonal (O(N)) against Eigen dense LU (O(N^3)) at N = 16 .. 1024;
#   cost per interface-well crossing of the stack solvers (cvode, cvode_dense, euler).
add_executable(stack_bench stack_bench.cpp)
target_link_libraries(stack_bench PRIVATE layer_stack Eigen3::Eigen benchmark::benchmark agingshear_warnings)

# bench/: micro-benchmarks, work-precision studies and peer comparisons (-DAGINGSHEAR_BENCHMARKS=ON);
# machine_probes/ holds the probes of the machine the numbers were taken on.
find_package(benchmark REQUIRED)
foreach(part pt md stack machine_probes)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()

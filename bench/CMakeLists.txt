# bench/: micro-benchmarks, work-precision studies and peer comparisons (-DAGINGSHEAR_BENCHMARKS=ON).
find_package(benchmark REQUIRED)
foreach(part pt md stack)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()

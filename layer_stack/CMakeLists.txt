# layer_stack: tier 2, N coupled aging PT interfaces in series (shear bands, lever rule).
add_library(layer_stack
  tridiagonal.cpp
  stack.cpp
  solvers.cpp
  band.cpp
  run.cpp
  flowcurve.cpp
  stop.cpp
  config.cpp)
target_include_directories(layer_stack PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(layer_stack
  PUBLIC pt_model aging core compare Eigen3::Eigen
  PRIVATE ode agingshear_warnings)

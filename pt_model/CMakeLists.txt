# pt_model: tier 1, the aging Prandtl-Tomlinson model (landscape, model, solvers, drivers).
add_library(pt_model
  params.cpp
  landscape.cpp
  model.cpp
  propagator.cpp
  solver.cpp
  drivers.cpp
  workprecision.cpp)
target_include_directories(pt_model PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pt_model
  PUBLIC aging core
  PRIVATE ode GSL::gsl agingshear_warnings)

# ode: the integrator glue that several tiers use, physics-free (the CVODE wrapper).
add_library(ode cvode.cpp)
target_include_directories(ode PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ode
  PUBLIC core
  PRIVATE SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared
          SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared agingshear_warnings)

agingshear_add_test(test_pt_model LIBS pt_model ode GSL::gsl SOURCES
  support.cpp test_landscape.cpp test_exact_well.cpp test_solvers.cpp test_params.cpp test_flowcurve.cpp
  test_exact_solver.cpp)

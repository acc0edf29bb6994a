agingshear_add_test(test_layer_stack LIBS layer_stack pt_model Eigen3::Eigen SOURCES
  support.cpp test_tridiagonal.cpp test_stack.cpp test_solvers.cpp test_band.cpp test_flowcurve.cpp test_stop.cpp
  test_creep.cpp test_params.cpp)

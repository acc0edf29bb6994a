agingshear_add_test(test_pt_model SOURCES test_pt_model.cpp LIBS pt_model ode GSL::gsl)

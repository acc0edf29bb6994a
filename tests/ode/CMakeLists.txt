agingshear_add_test(test_ode SOURCES test_cvode.cpp LIBS ode)

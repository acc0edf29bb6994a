agingshear_add_test(test_aging SOURCES test_aging.cpp LIBS aging GSL::gsl)

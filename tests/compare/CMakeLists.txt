agingshear_add_test(test_compare SOURCES test_read.cpp test_fits.cpp test_lever.cpp LIBS compare core)

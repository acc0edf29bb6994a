agingshear_add_test(test_md SOURCES test_md.cpp LIBS md)

agingshear_add_test(test_layer_stack SOURCES test_layer_stack.cpp LIBS layer_stack pt_model Eigen3::Eigen)

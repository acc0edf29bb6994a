agingshear_add_test(test_events SOURCES test_noise_floor.cpp test_catalogue.cpp test_trace_reader.cpp LIBS events core)

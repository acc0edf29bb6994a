agingshear_add_test(test_events SOURCES test_noise_floor.cpp test_catalogue.cpp test_trace_reader.cpp test_size_stats.cpp test_omori.cpp test_waiting.cpp test_ratestate.cpp LIBS events core)

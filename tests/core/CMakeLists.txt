agingshear_add_test(test_core SOURCES test_config.cpp test_output.cpp test_rng.cpp test_validate.cpp test_block_stats.cpp test_steady_state.cpp LIBS core)

agingshear_add_test(test_md LIBS md SOURCES
  support.cpp test_evaluators.cpp test_box.cpp test_neighbour_list.cpp test_integrator.cpp
  test_checkpoint.cpp test_stability.cpp test_flowcurve.cpp test_ratemap.cpp test_movie.cpp test_schedule.cpp)
target_compile_definitions(test_md PRIVATE AGINGSHEAR_MD_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
agingshear_add_test(test_md_team SOURCES test_team.cpp LIBS md)

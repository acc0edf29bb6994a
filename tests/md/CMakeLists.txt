agingshear_add_test(test_md SOURCES test_md.cpp LIBS md)
target_compile_definitions(test_md PRIVATE AGINGSHEAR_MD_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
agingshear_add_test(test_md_team SOURCES test_team.cpp LIBS md)

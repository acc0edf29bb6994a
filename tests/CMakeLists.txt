# One GoogleTest executable per tier; each folder's CMakeLists adds its own.
include(GoogleTest)

# agingshear_add_test(NAME SOURCES... LIBS ...): a test executable registered with CTest.
function(agingshear_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main agingshear_warnings)
  target_compile_definitions(${name} PRIVATE AGINGSHEAR_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

add_subdirectory(core)
add_subdirectory(aging)
add_subdirectory(ode)
add_subdirectory(events)
foreach(tier pt_model layer_stack md compare)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${tier}/CMakeLists.txt)
    add_subdirectory(${tier})
  endif()
endforeach()

# End-to-end checks of the command line (exit codes, messages, optional plots).
add_test(NAME cli_end_to_end COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_test.sh $<TARGET_FILE:agingshear>)
# md shear interrupted (SIGINT, SIGTERM, SIGKILL, a torn trace) and resumed: the same bytes.
add_test(NAME cli_resume COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/resume_test.sh $<TARGET_FILE:agingshear>)
# The MD protocols at a reduced size: files, resume without redoing finished points, bad input.
add_test(NAME cli_md_protocols COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/md_protocols_test.sh $<TARGET_FILE:agingshear>)
# agingshear events: a PT trace catalogued, the trace files of the tiers, bad input.
add_test(NAME cli_events COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/events_test.sh $<TARGET_FILE:agingshear>)
# md movie on a tiny run: an H.264 mp4, the first and last frames; bad input exits 2.
add_test(NAME cli_md_movie COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/md_movie_test.sh $<TARGET_FILE:agingshear>)
# md ratestep / heal / stickslip / stop at 100 disks: files, a resume equal to the whole run, bad input.
add_test(NAME cli_md_schedules COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/md_schedules_test.sh $<TARGET_FILE:agingshear>)
# agingshear compare: a small PT curve against the committed MD curve, a curve with itself, bad input.
add_test(NAME cli_compare COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/compare_test.sh $<TARGET_FILE:agingshear>)

# compare: flow curves of every tier read back, fitted, mapped onto one another; the lever rule.
add_library(compare
  src/curves.cpp
  src/fits.cpp
  src/lever.cpp
  src/fit_pt.cpp)
target_include_directories(compare PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(compare
  PUBLIC core
  PRIVATE pt_model GSL::gsl agingshear_warnings)

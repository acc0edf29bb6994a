add_library(aging aging.cpp)
target_include_directories(aging PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(aging PUBLIC core PRIVATE agingshear_warnings)

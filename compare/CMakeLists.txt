# compare: placeholder until the tier is built (an empty interface library keeps the CLI linking).
add_library(compare INTERFACE)
target_link_libraries(compare INTERFACE aging core)

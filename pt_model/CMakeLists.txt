# pt_model: placeholder until the tier is built (an empty interface library keeps the CLI linking).
add_library(pt_model INTERFACE)
target_link_libraries(pt_model INTERFACE aging core)

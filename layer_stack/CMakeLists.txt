# layer_stack: placeholder until the tier is built (an empty interface library keeps the CLI linking).
add_library(layer_stack INTERFACE)
target_link_libraries(layer_stack INTERFACE aging core)

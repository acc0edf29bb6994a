# md: placeholder until the tier is built (an empty interface library keeps the CLI linking).
add_library(md INTERFACE)
target_link_libraries(md INTERFACE aging core)

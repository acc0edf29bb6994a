# bench/pt: the tier-1 work-precision study and stability map. Results land in bench/results/
# (pt_work_precision.csv/.png, pt_stability_map.csv/.png). Run: cmake --build build --target pt_work_precision
add_custom_target(pt_work_precision
  COMMAND $<TARGET_FILE:agingshear> pt workprecision --out ${PROJECT_SOURCE_DIR}/bench/results --threads 2
  DEPENDS agingshear
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  COMMENT "PT work-precision study and stability map -> bench/results/pt_*"
  USES_TERMINAL)

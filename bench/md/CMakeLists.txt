# bench/md: timing and checks of the MD engine (standalone; the LAMMPS comparison is
# run_lammps_bench.sh). The probes of the machine itself are in bench/machine_probes/.
add_executable(md_bench md_bench.cpp)
target_link_libraries(md_bench PRIVATE md agingshear_warnings)
add_executable(md_dt_scan md_dt_scan.cpp)
target_link_libraries(md_dt_scan PRIVATE md agingshear_warnings)
add_executable(md_barostat_step md_barostat_step.cpp)
target_link_libraries(md_barostat_step PRIVATE md agingshear_warnings)

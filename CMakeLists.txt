cmake_minimum_required(VERSION 3.22)
project(agingshear VERSION 0.1.0 LANGUAGES C CXX)

# ---- options ---------------------------------------------------------------
option(AGINGSHEAR_OPENMP     "Use OpenMP threads (results never depend on the thread count)" ON)
option(AGINGSHEAR_BENCHMARKS "Build the bench/ targets (Google Benchmark)" OFF)
option(AGINGSHEAR_SANITIZE   "Build with -fsanitize=address,undefined (use with CMAKE_BUILD_TYPE=Debug)" OFF)
option(AGINGSHEAR_TESTS      "Build the GoogleTest suites" ON)
option(AGINGSHEAR_NATIVE     "Tune for the build machine (-march=native)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Warnings for every target of the project, through one interface target.
add_library(agingshear_warnings INTERFACE)
target_compile_options(agingshear_warnings INTERFACE -Wall -Wextra -Wpedantic)
if(AGINGSHEAR_SANITIZE)
  target_compile_options(agingshear_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(agingshear_warnings INTERFACE -fsanitize=address,undefined)
endif()
if(AGINGSHEAR_NATIVE)
  target_compile_options(agingshear_warnings INTERFACE -march=native)
endif()
if(NOT AGINGSHEAR_OPENMP)
  # the OpenMP pragmas are meant to be ignored in a serial build
  target_compile_options(agingshear_warnings INTERFACE -Wno-unknown-pragmas)
endif()

# ---- dependencies (all from Debian's packages; ./run.sh installs them) -------
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(GSL REQUIRED)
find_package(SUNDIALS REQUIRED)  # targets SUNDIALS::cvode_shared, SUNDIALS::nvecserial_shared, ...
find_package(PkgConfig)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)
if(AGINGSHEAR_OPENMP)
  find_package(OpenMP REQUIRED)
endif()

# Version and git revision, recorded in every run.json.
execute_process(COMMAND git rev-parse --short=12 HEAD
                WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE AGINGSHEAR_GIT_REV OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET)
execute_process(COMMAND git status --porcelain --untracked-files=no
                WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE AGINGSHEAR_GIT_DIRTY OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET)
if(NOT AGINGSHEAR_GIT_REV)
  set(AGINGSHEAR_GIT_REV "unknown")
elseif(AGINGSHEAR_GIT_DIRTY)
  set(AGINGSHEAR_GIT_REV "${AGINGSHEAR_GIT_REV}-dirty")
endif()

# ---- the house ---------------------------------------------------------------
add_subdirectory(core)
add_subdirectory(aging)
add_subdirectory(ode)
add_subdirectory(events)
add_subdirectory(pt_model)
add_subdirectory(layer_stack)
add_subdirectory(md)
add_subdirectory(compare)
add_subdirectory(cli)

if(AGINGSHEAR_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(AGINGSHEAR_BENCHMARKS)
  add_subdirectory(bench)
endif()

# The C examples built against an installed hddyn:
#   cmake -S examples/c -B build-examples -DCMAKE_PREFIX_PATH=/where/hddyn/is/installed
cmake_minimum_required(VERSION 3.20)
project(hddyn_examples LANGUAGES C)
find_package(hddyn 0.1 REQUIRED OPTIONAL_COMPONENTS mpi)
add_executable(actuator_run actuator_run.c)
target_link_libraries(actuator_run PRIVATE hddyn::hddyn)
add_executable(spindle_modes spindle_modes.c)
target_link_libraries(spindle_modes PRIVATE hddyn::hddyn)
add_executable(sweep_run sweep_run.c)
target_link_libraries(sweep_run PRIVATE hddyn::hddyn)
# the static library: its dependencies come from hddynConfig.cmake
add_executable(actuator_run_static actuator_run.c)
target_link_libraries(actuator_run_static PRIVATE hddyn::hddyn_static)
# the sweep over MPI ranks, when the MPI component is there (find_package(hddyn COMPONENTS mpi))
if(TARGET hddyn::hddyn_mpi)
  add_executable(sweep_mpi_run sweep_mpi_run.c)
  target_link_libraries(sweep_mpi_run PRIVATE hddyn::hddyn_mpi)
endif()

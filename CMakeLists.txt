cmake_minimum_required(VERSION 3.20)
# The version is written once, in include/hddyn/core.h (HDD_VERSION_STRING).
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/include/hddyn/core.h HDD_VERSION_LINE REGEX "define HDD_VERSION_STRING")
string(REGEX MATCH "[0-9]+\\.[0-9]+\\.[0-9]+" HDD_VERSION "${HDD_VERSION_LINE}")
project(hddyn VERSION ${HDD_VERSION} LANGUAGES C)
include(GNUInstallDirs)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

# -Werror belongs to the test builds (scripts/build --test, scripts/test's asan and fuzz
# trees); a user's build of any build type and compiler warns but never fails on a warning.
option(HDD_WERROR "Treat warnings as errors (the test builds turn it on)" OFF)
option(HDD_SANITIZE "Build with AddressSanitizer and UBSan" OFF)

add_compile_options(-Wall -Wextra -Wshadow -Wconversion -Wstrict-prototypes)
if(HDD_WERROR)
  add_compile_options(-Werror)
endif()
if(HDD_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
# libFuzzer harnesses (fuzz/, docs/hardening.md): configure a separate tree with clang, e.g.
#   CC=clang cmake -S . -B build-fuzz -DHDD_FUZZ=ON -DHDD_WERROR=ON && cmake --build build-fuzz --target fuzzers
option(HDD_FUZZ "Build the libFuzzer harnesses in fuzz/ (clang only; instruments the library)" OFF)
if(HDD_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "HDD_FUZZ needs clang (CC=clang): libFuzzer is part of clang")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
add_compile_definitions(_XOPEN_SOURCE=700)

find_package(PkgConfig REQUIRED)
pkg_check_modules(INIH REQUIRED IMPORTED_TARGET inih)
pkg_check_modules(JANSSON REQUIRED IMPORTED_TARGET jansson)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)
pkg_check_modules(ARPACK REQUIRED IMPORTED_TARGET arpack)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3) # FFTs of the frf module (src/frf/estimate.c)
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt) # BOBYQA of hddyn update (src/update/solve.c)
find_package(LAPACK REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS C)
find_package(MPI REQUIRED COMPONENTS C)
find_library(SUNDIALS_CVODE sundials_cvode REQUIRED)
find_library(SUNDIALS_NVECSERIAL sundials_nvecserial REQUIRED)
find_library(CHOLMOD_LIB cholmod REQUIRED)
find_library(SUITESPARSECONFIG_LIB suitesparseconfig REQUIRED) # SuiteSparse_config (src/eig/sparse.c)
find_library(LAPACKE_LIB lapacke REQUIRED)
find_library(SLICOT_LIB slicot REQUIRED) # SB03MD, the discrete Lyapunov equation (src/dlti/covariance.c)
find_path(CHOLMOD_INCLUDE cholmod.h PATH_SUFFIXES suitesparse REQUIRED)

# One library, one directory per module; every .c under src/ belongs to it.
file(GLOB_RECURSE HDD_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/*.c)
# ... except src/sweep_mpi: the sweep's MPI communicator is the separate libhddyn_mpi (below),
# so that libhddyn does not link MPI (include/hddyn/sweep_mpi.h)
list(FILTER HDD_SOURCES EXCLUDE REGEX "/src/sweep_mpi/")
# The thesis arm deck is built into the library, so that `hddyn reproduce` runs anywhere.
set(HDD_ARM_DECK ${CMAKE_SOURCE_DIR}/examples/thesis/arm.inp)
set(HDD_ARM_C ${CMAKE_BINARY_DIR}/generated/arm_deck.c)
add_custom_command(OUTPUT ${HDD_ARM_C}
  COMMAND ${CMAKE_COMMAND} -DIN=${HDD_ARM_DECK} -DOUT=${HDD_ARM_C} -DSYM=hdd_thesis_arm_deck
          -P ${CMAKE_SOURCE_DIR}/cmake/embed.cmake
  DEPENDS ${HDD_ARM_DECK} ${CMAKE_SOURCE_DIR}/cmake/embed.cmake)
# The thesis spindle as a finite-element rotor: `hddyn rotor` with no file.
set(HDD_ROTOR_INI ${CMAKE_SOURCE_DIR}/examples/rotor/thesis_spindle.ini)
set(HDD_ROTOR_C ${CMAKE_BINARY_DIR}/generated/rotor_spindle.c)
add_custom_command(OUTPUT ${HDD_ROTOR_C}
  COMMAND ${CMAKE_COMMAND} -DIN=${HDD_ROTOR_INI} -DOUT=${HDD_ROTOR_C} -DSYM=rd_thesis_spindle_ini
          -P ${CMAKE_SOURCE_DIR}/cmake/embed.cmake
  DEPENDS ${HDD_ROTOR_INI} ${CMAKE_SOURCE_DIR}/cmake/embed.cmake)
# The IEEJ/NSS HDD benchmark example and its RRO sequence, for the report's servo section.
set(HDD_IEEJ_C ${CMAKE_BINARY_DIR}/generated/ieej_v1.c)
set(HDD_IEEJ_RRO_C ${CMAKE_BINARY_DIR}/generated/ieej_rro.c)
add_custom_command(OUTPUT ${HDD_IEEJ_C}
  COMMAND ${CMAKE_COMMAND} -DIN=${CMAKE_SOURCE_DIR}/examples/servo/ieej_v1.ini -DOUT=${HDD_IEEJ_C} -DSYM=hdd_ieej_v1_ini
          -P ${CMAKE_SOURCE_DIR}/cmake/embed.cmake
  DEPENDS ${CMAKE_SOURCE_DIR}/examples/servo/ieej_v1.ini ${CMAKE_SOURCE_DIR}/cmake/embed.cmake)
add_custom_command(OUTPUT ${HDD_IEEJ_RRO_C}
  COMMAND ${CMAKE_COMMAND} -DIN=${CMAKE_SOURCE_DIR}/examples/servo/ieej_rro_sequence.csv -DOUT=${HDD_IEEJ_RRO_C}
          -DSYM=hdd_ieej_rro_csv -P ${CMAKE_SOURCE_DIR}/cmake/embed.cmake
  DEPENDS ${CMAKE_SOURCE_DIR}/examples/servo/ieej_rro_sequence.csv ${CMAKE_SOURCE_DIR}/cmake/embed.cmake)
# The sources are compiled once (position-independent) into both libraries: libhddyn.a, which
# the tests and the program link, and libhddyn.so.MAJOR, which pkg-config, the CMake package
# and the Python package use (docs/api.md). Only the hdd_* names are exported from the shared
# library (cmake/hddyn.map).
add_library(hddyn_objects OBJECT ${HDD_SOURCES} ${HDD_ARM_C} ${HDD_ROTOR_C} ${HDD_IEEJ_C} ${HDD_IEEJ_RRO_C})
set_target_properties(hddyn_objects PROPERTIES POSITION_INDEPENDENT_CODE ON)
set(HDD_PRIVATE_DEPS PkgConfig::INIH PkgConfig::JANSSON PkgConfig::PLPLOT PkgConfig::ARPACK PkgConfig::FFTW3 PkgConfig::NLOPT
  ${SUNDIALS_CVODE} ${SUNDIALS_NVECSERIAL} ${CHOLMOD_LIB} ${SUITESPARSECONFIG_LIB} ${SLICOT_LIB} ${LAPACKE_LIB}
  ${LAPACK_LIBRARIES} OpenMP::OpenMP_C m)
target_include_directories(hddyn_objects PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_SOURCE_DIR}/src ${CHOLMOD_INCLUDE})
target_link_libraries(hddyn_objects PRIVATE ${HDD_PRIVATE_DEPS})

add_library(hddyn STATIC $<TARGET_OBJECTS:hddyn_objects>)
target_include_directories(hddyn PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(hddyn PUBLIC ${HDD_PRIVATE_DEPS})

add_library(hddyn_shared SHARED $<TARGET_OBJECTS:hddyn_objects>)
set_target_properties(hddyn_shared PROPERTIES OUTPUT_NAME hddyn VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR} EXPORT_NAME hddyn
  LINK_DEPENDS ${CMAKE_SOURCE_DIR}/cmake/hddyn.map)
target_link_options(hddyn_shared PRIVATE -Wl,--version-script=${CMAKE_SOURCE_DIR}/cmake/hddyn.map -Wl,--no-undefined)
target_include_directories(hddyn_shared PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(hddyn_shared PRIVATE ${HDD_PRIVATE_DEPS})
add_library(hddyn::hddyn ALIAS hddyn_shared)

# libhddyn_mpi: the sweep job's MPI communicator (hdd_sweep_mpi_init), static, over libhddyn
file(GLOB HDD_MPI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/sweep_mpi/*.c)
add_library(hddyn_mpi STATIC ${HDD_MPI_SOURCES})
target_include_directories(hddyn_mpi PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# in the build tree over the static libhddyn (the program's); installed, over the shared one
# (find_package(hddyn COMPONENTS mpi): hddyn::hddyn_mpi; pkg-config hddyn-mpi)
target_link_libraries(hddyn_mpi PUBLIC $<BUILD_INTERFACE:hddyn> $<INSTALL_INTERFACE:hddyn::hddyn> MPI::MPI_C)

# The benchmark harness of `hddyn bench` (bench/harness/hddyn_bench.h): an internal static library
# of the program, neither installed nor part of libhddyn's API
file(GLOB HDD_BENCH_HARNESS_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/bench/harness/*.c)
add_library(hddyn_bench STATIC ${HDD_BENCH_HARNESS_SOURCES})
target_include_directories(hddyn_bench PUBLIC ${CMAKE_SOURCE_DIR}/bench/harness)
target_link_libraries(hddyn_bench PRIVATE hddyn)

file(GLOB HDD_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/cli/*.c)
add_executable(hddyn_cli ${HDD_CLI_SOURCES})
set_target_properties(hddyn_cli PROPERTIES OUTPUT_NAME hddyn)
target_link_libraries(hddyn_cli PRIVATE hddyn_bench hddyn_mpi hddyn)

file(GLOB HDD_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/bench/*.c)
foreach(src ${HDD_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE hddyn)
endforeach()

include(cmake/install.cmake)
include(cmake/python.cmake)

enable_testing()
add_subdirectory(tests)
if(HDD_FUZZ)
  add_subdirectory(fuzz)
endif()

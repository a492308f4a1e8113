# Unit tests: every tests/unit/test_*.c is one cmocka program and one ctest test.
# CLI tests: every tests/cli/*.sh runs with HDDYN (the binary), SRC (source dir) and
# TMPDIR_BASE (a scratch dir) set; exit 0 passes, 77 skips.
pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)

# Shared test code (fixtures, the checking allocator): tests/unit/support/*.c, one static
# library every unit test links; its headers are included as "support/NAME.h".
file(GLOB HDD_TEST_SUPPORT CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/support/*.c)
add_library(hdd_test_support STATIC ${HDD_TEST_SUPPORT})
target_include_directories(hdd_test_support PUBLIC ${CMAKE_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR}/unit)
target_link_libraries(hdd_test_support PUBLIC hddyn PkgConfig::CMOCKA)
target_compile_definitions(hdd_test_support PRIVATE HDD_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

file(GLOB HDD_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_*.c)
foreach(src ${HDD_UNIT_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR}/unit)
  target_link_libraries(${name} PRIVATE hdd_test_support hddyn PkgConfig::CMOCKA)
  target_compile_definitions(${name} PRIVATE HDD_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_test(NAME unit/${name} COMMAND ${name})
  set_tests_properties(unit/${name} PROPERTIES ENVIRONMENT "HDD_SOURCE_DIR=${CMAKE_SOURCE_DIR}" LABELS unit TIMEOUT 600)
endforeach()

file(GLOB HDD_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
foreach(src ${HDD_CLI_TESTS})
  get_filename_component(name ${src} NAME_WE)
  # through run-cli-test.sh: with HDD_MEMCHECK=1 it runs the script with HDDYN under valgrind
  # (scripts/test); scripts marked "# hardening: no-valgrind" get the label no-valgrind.
  add_test(NAME cli/${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run-cli-test.sh ${src})
  set(labels cli)
  file(STRINGS ${src} novg REGEX "^# hardening: no-valgrind")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${src})
  if(novg)
    list(APPEND labels no-valgrind)
  endif()
  # a script that holds "# ctest: timeout SECONDS" gets that timeout instead of 900 s (it is
  # a hang detector only: build_types.sh compiles the sources eight times, minutes on a busy machine)
  set(timeout 900)
  file(STRINGS ${src} tmo REGEX "^# ctest: timeout [0-9]+")
  if(tmo)
    string(REGEX REPLACE "^# ctest: timeout ([0-9]+).*" "\\1" timeout "${tmo}")
  endif()
  set_tests_properties(cli/${name} PROPERTIES
    ENVIRONMENT "HDDYN=$<TARGET_FILE:hddyn_cli>;SRC=${CMAKE_SOURCE_DIR};TMPDIR_BASE=${CMAKE_CURRENT_BINARY_DIR}/tmp"
    LABELS "${labels}" SKIP_RETURN_CODE 77 TIMEOUT ${timeout})
endforeach()

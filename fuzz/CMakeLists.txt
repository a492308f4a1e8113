# fuzz/CMakeLists.txt: every fuzz/fuzz_*.c is one libFuzzer harness (built only with HDD_FUZZ=ON,
# clang). The harnesses link the instrumented library; fuzz_cli also links the CLI's argument
# helpers (cli/common.c). `cmake --build build-fuzz --target fuzzers` builds them all.
file(GLOB HDD_FUZZERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.c)
add_custom_target(fuzzers)
foreach(src ${HDD_FUZZERS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} EXCLUDE_FROM_ALL ${src} ${CMAKE_SOURCE_DIR}/cli/common.c)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/cli ${CMAKE_SOURCE_DIR}/src)
  target_link_libraries(${name} PRIVATE hddyn)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(fuzzers ${name})
endforeach()

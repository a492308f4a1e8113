# install.cmake: what `cmake --install` puts where (docs/api.md "Installing"): both libraries,
# the public headers, the hddyn program, its man page (generated from `hddyn help`), hddyn.pc,
# hddyn-mpi.pc and the CMake package (find_package(hddyn): targets hddyn::hddyn, shared, and
# hddyn::hddyn_static; with COMPONENTS mpi, hddyn::hddyn_mpi). Also the Debian package (cpack -G DEB).
include(CMakePackageConfigHelpers)

# man page hddyn.1 from the program's own help texts, so the two cannot disagree
set(HDD_MAN ${CMAKE_BINARY_DIR}/man/hddyn.1)
add_custom_command(OUTPUT ${HDD_MAN}
  COMMAND ${CMAKE_COMMAND} -DHDDYN=$<TARGET_FILE:hddyn_cli> -DOUT=${HDD_MAN} -DVERSION=${PROJECT_VERSION}
          -P ${CMAKE_SOURCE_DIR}/cmake/manpage.cmake
  DEPENDS hddyn_cli ${CMAKE_SOURCE_DIR}/cmake/manpage.cmake)
add_custom_target(manpage ALL DEPENDS ${HDD_MAN})

install(TARGETS hddyn_shared EXPORT hddynTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT runtime NAMELINK_COMPONENT dev
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS hddyn EXPORT hddynTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev)
set_target_properties(hddyn PROPERTIES EXPORT_NAME hddyn_static)
# libhddyn_mpi.a (sweep_mpi.h), static, over libhddyn and MPI: its own export set, loaded by
# find_package(hddyn COMPONENTS mpi), so that hddyn::hddyn alone never needs MPI; and its own
# pkg-config module, hddyn-mpi
install(TARGETS hddyn_mpi EXPORT hddynMpiTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev)
install(TARGETS hddyn_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/include/hddyn DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT dev
  FILES_MATCHING PATTERN "*.h")
install(FILES ${HDD_MAN} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT runtime)

# pkg-config: the shared library by default; `pkg-config --static` adds the private libraries
set(HDD_PC_LIBS_PRIVATE "")
foreach(lib ${SUNDIALS_CVODE} ${SUNDIALS_NVECSERIAL} ${CHOLMOD_LIB} ${SUITESPARSECONFIG_LIB} ${SLICOT_LIB} ${LAPACKE_LIB} ${LAPACK_LIBRARIES})
  get_filename_component(n ${lib} NAME_WE)
  string(REGEX REPLACE "^lib" "" n ${n})
  string(APPEND HDD_PC_LIBS_PRIVATE " -l${n}")
endforeach()
string(APPEND HDD_PC_LIBS_PRIVATE " ${OpenMP_C_FLAGS} -lm")
# the prefix relative to the .pc file, so that an installed tree can be moved
file(RELATIVE_PATH HDD_PC_TO_PREFIX /p/${CMAKE_INSTALL_LIBDIR}/pkgconfig /p)
configure_file(${CMAKE_SOURCE_DIR}/cmake/hddyn.pc.in ${CMAKE_BINARY_DIR}/hddyn.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/hddyn.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig COMPONENT dev)
# hddyn-mpi.pc: libhddyn_mpi.a, then MPI's libraries (as FindMPI found them), then hddyn's
set(HDD_PC_MPI_LIBS "")
foreach(n ${MPI_C_LIB_NAMES})
  get_filename_component(d ${MPI_${n}_LIBRARY} DIRECTORY)
  string(APPEND HDD_PC_MPI_LIBS " -L${d} -l${n}")
endforeach()
if(MPI_C_LINK_FLAGS)
  string(APPEND HDD_PC_MPI_LIBS " ${MPI_C_LINK_FLAGS}")
endif()
configure_file(${CMAKE_SOURCE_DIR}/cmake/hddyn-mpi.pc.in ${CMAKE_BINARY_DIR}/hddyn-mpi.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/hddyn-mpi.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig COMPONENT dev)

# CMake package
set(HDD_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/hddyn)
install(EXPORT hddynTargets NAMESPACE hddyn:: DESTINATION ${HDD_CMAKE_DIR} COMPONENT dev)
install(EXPORT hddynMpiTargets NAMESPACE hddyn:: DESTINATION ${HDD_CMAKE_DIR} COMPONENT dev)
configure_package_config_file(${CMAKE_SOURCE_DIR}/cmake/hddynConfig.cmake.in
  ${CMAKE_BINARY_DIR}/hddynConfig.cmake INSTALL_DESTINATION ${HDD_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/hddynConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_BINARY_DIR}/hddynConfig.cmake ${CMAKE_BINARY_DIR}/hddynConfigVersion.cmake
  DESTINATION ${HDD_CMAKE_DIR} COMPONENT dev)

# Debian package: `cpack -G DEB` in the build tree; dependencies from dpkg-shlibdeps
set(CPACK_PACKAGE_NAME hddyn)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "hddyn developers <hddyn@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "vibration analysis of hard-disk-drive mechanics (library and program)")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libinih-dev, libjansson-dev, libplplot-dev, libarpack2-dev, libfftw3-dev, libnlopt-dev, libsundials-dev, libsuitesparse-dev, libslicot-dev, liblapacke-dev, libomp-dev | libgomp1")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "libopenmpi-dev")  # for programs that link libhddyn_mpi.a (hddyn-mpi.pc)
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "plplot-driver-cairo, fonts-dejavu-core, python3, python3-numpy, python3-cffi-backend")
include(CPack)

# What `cmake --install build --prefix P` puts in P, and `cpack -G DEB` packages (prefix /usr).
include(CMakePackageConfigHelpers)

# The libraries a C++ program builds on, with their exported names: tres::resilience, ...
set(TRES_EXPORTED_LIBRARIES core stats optimizer regression adaptation resilience self_modeling
  baselines ite protocol platform)
foreach(name ${TRES_EXPORTED_LIBRARIES})
  set_target_properties(tres_${name} PROPERTIES EXPORT_NAME ${name})
  install(TARGETS tres_${name} EXPORT tresTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY src/${name}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/tres/${name}
    FILES_MATCHING PATTERN "*.hpp")
endforeach()
set(TRES_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/tres)
install(EXPORT tresTargets NAMESPACE tres:: DESTINATION ${TRES_CMAKE_DIR})
configure_package_config_file(cmake/tresConfig.cmake.in ${PROJECT_BINARY_DIR}/tresConfig.cmake
  INSTALL_DESTINATION ${TRES_CMAKE_DIR})
# 0.x: a new minor version may change the interfaces.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/tresConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/tresConfig.cmake ${PROJECT_BINARY_DIR}/tresConfigVersion.cmake
  DESTINATION ${TRES_CMAKE_DIR})

# The program and the files it finds beside it (src/platforms/shared_files.hpp).
install(TARGETS tres RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
set(TRES_SHARED_DIR ${CMAKE_INSTALL_DATADIR}/tres)
install(DIRECTORY data robots DESTINATION ${TRES_SHARED_DIR})
install(FILES scripts/figures.py DESTINATION ${TRES_SHARED_DIR}/scripts)
install(DIRECTORY examples/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/examples)

# Debian: the run-time packages the program and the module link against, found by
# dpkg-shlibdeps, and the ones they start or import.
set(CPACK_PACKAGE_NAME tres)
set(CPACK_PACKAGE_CONTACT "tres maintainers <tres@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
  "T-Resilience: fast damage recovery for legged robots (program, Python module, C++ libraries)")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# The module is built for this python3 (its minor version).
math(EXPR TRES_PYTHON_NEXT_MINOR "${Python_VERSION_MINOR} + 1")
set(CPACK_DEBIAN_PACKAGE_DEPENDS "python3 (>= ${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}), \
python3 (<< ${Python_VERSION_MAJOR}.${TRES_PYTHON_NEXT_MINOR}), python3-numpy, ffmpeg, openmpi-bin, \
libgl1-mesa-dri")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "python3-matplotlib")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
include(CPack)

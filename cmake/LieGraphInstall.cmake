# Install rules: headers under <prefix>/include/liegraph/<folder>/, the
# libraries, the tools, and a relocatable LieGraphConfig.cmake exporting the
# targets with the namespace liegraph::.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# Only the public headers: each folder's internal/ stays behind.
foreach(folder manifold core datasets solver)
  file(GLOB headers "${PROJECT_SOURCE_DIR}/${folder}/*.h")
  install(FILES ${headers} DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/liegraph/${folder}")
endforeach()

install(TARGETS liegraph_lie liegraph_manifolds liegraph_core liegraph_datasets liegraph_solver
        EXPORT LieGraphTargets
        ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}"
        LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}"
        INCLUDES DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")
if(LIEGRAPH_BUILD_TOOLS)
  install(TARGETS liegraph_solve liegraph_generate RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
endif()

set(config_dir "${CMAKE_INSTALL_LIBDIR}/cmake/LieGraph")
install(EXPORT LieGraphTargets NAMESPACE liegraph:: DESTINATION "${config_dir}")
configure_package_config_file("${PROJECT_SOURCE_DIR}/cmake/LieGraphConfig.cmake.in"
                              "${PROJECT_BINARY_DIR}/LieGraphConfig.cmake"
                              INSTALL_DESTINATION "${config_dir}")
write_basic_package_version_file("${PROJECT_BINARY_DIR}/LieGraphConfigVersion.cmake"
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/LieGraphConfig.cmake"
              "${PROJECT_BINARY_DIR}/LieGraphConfigVersion.cmake"
        DESTINATION "${config_dir}")

# The installed CMake package: `find_package(granpen)` in another project gives the targets
# granpen::core, granpen::closedform, granpen::mesh, granpen::slipline, granpen::fem,
# granpen::dem and granpen::compare (static libraries, headers under include/granpen/ included as
# "closedform/wg_malt.hpp"). The libraries and
# headers are installed by granpen_install_library (cmake/GranpenHelpers.cmake); this file adds
# the generated headers, the export set and granpenConfig.cmake / granpenConfigVersion.cmake.
include(CMakePackageConfigHelpers)

install(FILES ${PROJECT_BINARY_DIR}/generated/core/version.hpp
              ${PROJECT_BINARY_DIR}/generated/core/builtin_materials.hpp
        DESTINATION ${GRANPEN_INSTALL_INCLUDEDIR}/core)

install(EXPORT granpenTargets NAMESPACE granpen:: FILE granpenTargets.cmake
        DESTINATION ${GRANPEN_INSTALL_CMAKEDIR})

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/granpenConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/granpenConfig.cmake
                              INSTALL_DESTINATION ${GRANPEN_INSTALL_CMAKEDIR})
# 0.x: a minor version may change the interface.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/granpenConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/granpenConfig.cmake
              ${PROJECT_BINARY_DIR}/granpenConfigVersion.cmake
        DESTINATION ${GRANPEN_INSTALL_CMAKEDIR})

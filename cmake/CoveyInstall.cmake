# What `cmake --install BUILD --prefix P` puts in P, for projects that use covey (docs/deploy.md):
#   include/covey/<layer>/*.h        every built layer's headers
#   lib/libcovey_<layer>.so          the layers, each finding the others beside it ($ORIGIN)
#   bin/covey                        the program
#   lib/cmake/covey/                 find_package(covey): the targets covey::<layer> (core, env, comm,
#                                    config, envs_<family>, nn, policy, rl, algos, eval, train),
#                                    covey::envs (every env family) and covey::learn (everything
#                                    that trains), their dependencies found with find_dependency,
#                                    and the version file
#   lib/pkgconfig/covey-envs.pc      the simulators, for other build systems; covey-policy.pc adds
#                                    the deployment layer and LibTorch
include(CMakePackageConfigHelpers)
set(COVEY_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/covey)

get_property(covey_layers GLOBAL PROPERTY COVEY_LAYERS)
set(covey_family_libs "")
foreach(layer ${covey_layers})
  get_target_property(short ${layer} EXPORT_NAME)
  if(short MATCHES "^envs_(.*)$")
    set(dir covey/envs/${CMAKE_MATCH_1})
    string(APPEND covey_family_libs " -l${layer}")
  else()
    set(dir covey/${short})
  endif()
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/${dir}
          FILES_MATCHING PATTERN "*.h")
endforeach()
set_target_properties(covey_envs PROPERTIES EXPORT_NAME envs)
set(covey_exported ${covey_layers} covey_envs)
if(COVEY_WITH_TORCH)
  add_library(covey_learn INTERFACE)
  target_link_libraries(covey_learn INTERFACE covey_train covey_envs)
  set_target_properties(covey_learn PROPERTIES EXPORT_NAME learn)
  list(APPEND covey_exported covey_learn)
endif()
install(TARGETS ${covey_exported} EXPORT covey-targets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT covey-targets NAMESPACE covey:: DESTINATION ${COVEY_CMAKE_DIR})

set_target_properties(covey PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS covey RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/covey-config.cmake.in
                              ${CMAKE_BINARY_DIR}/package/covey-config.cmake INSTALL_DESTINATION ${COVEY_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/package/covey-config-version.cmake VERSION ${PROJECT_VERSION}
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/package/covey-config.cmake ${CMAKE_BINARY_DIR}/package/covey-config-version.cmake
        DESTINATION ${COVEY_CMAKE_DIR})

# pkg-config files find the prefix from their own place (${pcfiledir}), so --prefix may change at
# install time.
configure_file(${PROJECT_SOURCE_DIR}/cmake/covey-envs.pc.in ${CMAKE_BINARY_DIR}/package/covey-envs.pc @ONLY)
set(covey_pc_files ${CMAKE_BINARY_DIR}/package/covey-envs.pc)
if(COVEY_WITH_TORCH)
  set(covey_torch_dirs ${TORCH_INCLUDE_DIRS})
  list(REMOVE_ITEM covey_torch_dirs /usr/include)  # a system directory is searched anyway
  list(JOIN covey_torch_dirs " -I" covey_torch_includes)
  configure_file(${PROJECT_SOURCE_DIR}/cmake/covey-policy.pc.in ${CMAKE_BINARY_DIR}/package/covey-policy.pc @ONLY)
  list(APPEND covey_pc_files ${CMAKE_BINARY_DIR}/package/covey-policy.pc)
endif()
install(FILES ${covey_pc_files} DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

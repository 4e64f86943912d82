find_package(GTest REQUIRED)
# Two places hold tests: this tree (core, firmware, e2e, arm, bench, fuzz seeds, tools,
# support) and each hal device component's own test/ folder (hal/<device>/test/, beside its
# interface, codec/, driver and sim/). Both are built only here, with RGBDMON_BUILD_TESTS;
# the component tests' build folders stay build/tests/hal/<device>.
file(GLOB_RECURSE _test_lists CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
foreach(f ${_test_lists})
  get_filename_component(d ${f} DIRECTORY)
  file(RELATIVE_PATH rel ${CMAKE_CURRENT_SOURCE_DIR} ${d})
  add_subdirectory(${d} ${CMAKE_CURRENT_BINARY_DIR}/${rel})
endforeach()
file(GLOB _component_test_lists CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/hal/*/test/CMakeLists.txt)
foreach(f ${_component_test_lists})
  get_filename_component(d ${f} DIRECTORY)
  get_filename_component(component ${d} DIRECTORY)
  get_filename_component(component ${component} NAME)
  add_subdirectory(${d} ${CMAKE_CURRENT_BINARY_DIR}/hal/${component})
endforeach()

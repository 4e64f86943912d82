# install(): what a board gets (scripts/package builds the .deb from it; `cmake --install`
# with DESTDIR does the same by hand). The product binary, the board data (devices, capacities,
# default site files, systemd units, udev and sysusers files) and the manual page. No
# simulator and no tests.
include(GNUInstallDirs)
# The shipped binary's relocations are resolved at start and its GOT made read-only (relro +
# bindnow, as Debian's hardening flags do; lintian: hardening-no-bindnow). A link option only.
if(NOT RGBDMON_SANITIZE)
  target_link_options(rgbdmon PRIVATE -Wl,-z,relro -Wl,-z,now)
endif()
install(TARGETS rgbdmon RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(b rpi4 bbb)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/board/${b}/ DESTINATION ${CMAKE_INSTALL_DATADIR}/rgbdmon/board/${b}
          FILE_PERMISSIONS OWNER_READ OWNER_WRITE GROUP_READ WORLD_READ)
endforeach()
install(FILES ${PROJECT_SOURCE_DIR}/docs/rgbdmon.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
install(FILES ${PROJECT_SOURCE_DIR}/board/README.md DESTINATION ${CMAKE_INSTALL_DATADIR}/rgbdmon/board)

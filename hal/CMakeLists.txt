# hal: small device interfaces, Linux drivers and simulated devices.
foreach(m sim tls device clock serial gpio watchdog systemd camera lvdt instrument geocom import)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${m}/CMakeLists.txt)
    add_subdirectory(${m})
  endif()
endforeach()

# libFuzzer targets for every parser that meets outside bytes. Built only by the fuzz
# configuration (scripts/fuzz: clang, -DRGBDMON_FUZZ=ON); the normal build, whose
# tests/CMakeLists.txt globs every test folder, skips this one.
if(NOT RGBDMON_FUZZ)
  return()
endif()

# rgbdmon_fuzz(<name> SOURCE file.cpp LIBS lib... [DEFINES X=1 ...]) -> build-fuzz/fuzz/<name>
function(rgbdmon_fuzz name)
  cmake_parse_arguments(F "" "SOURCE" "LIBS;DEFINES" ${ARGN})
  add_executable(${name} ${F_SOURCE})
  target_link_libraries(${name} PRIVATE ${F_LIBS})
  target_compile_definitions(${name} PRIVATE ${F_DEFINES} RGBDMON_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
endfunction()

rgbdmon_fuzz(fuzz_epoch_json SOURCE fuzz_epoch_json.cpp LIBS core_io)
rgbdmon_fuzz(fuzz_jobxml SOURCE fuzz_jobxml.cpp LIBS core_io)
foreach(fmt ply pts ptx xyz)
  rgbdmon_fuzz(fuzz_${fmt} SOURCE fuzz_cloud.cpp LIBS core_io DEFINES FUZZ_CLOUD_READER=read_${fmt})
endforeach()
rgbdmon_fuzz(fuzz_las SOURCE fuzz_las.cpp LIBS core_io)
rgbdmon_fuzz(fuzz_e57 SOURCE fuzz_e57.cpp LIBS core_io)
rgbdmon_fuzz(fuzz_geocom SOURCE fuzz_geocom.cpp LIBS hal_geocom_codec)
rgbdmon_fuzz(fuzz_modbus SOURCE fuzz_modbus.cpp LIBS hal_lvdt_codec)
rgbdmon_fuzz(fuzz_lvdt SOURCE fuzz_lvdt.cpp LIBS hal_lvdt_codec)
rgbdmon_fuzz(fuzz_mqtt SOURCE fuzz_mqtt.cpp LIBS core_wire)
rgbdmon_fuzz(fuzz_cbor SOURCE fuzz_cbor.cpp LIBS core_wire)
rgbdmon_fuzz(fuzz_console SOURCE fuzz_console.cpp LIBS core_console)
rgbdmon_fuzz(fuzz_config SOURCE fuzz_config.cpp LIBS firmware_config)

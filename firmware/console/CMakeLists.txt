rgbdmon_module(firmware_console DEPS firmware_config core_console firmware_storage firmware_uplink hal_clock ${RGBDMON_MBEDCRYPTO})
target_include_directories(firmware_console PRIVATE ${CMAKE_BINARY_DIR}/generated)  # firmware/version.hpp

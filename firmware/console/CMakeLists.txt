rgbdmon_module(firmware_console DEPS firmware_config core_console firmware_storage ${RGBDMON_MBEDCRYPTO})

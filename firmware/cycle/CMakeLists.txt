rgbdmon_module(firmware_cycle DEPS firmware_console firmware_storage firmware_uplink board_common core_pipeline core_report core_geometry
               firmware_config core_io hal_import hal_instrument hal_lvdt hal_gpio hal_clock hal_watchdog)

# firmware/commands: the subcommands of the product binary (and of rgbdmon-sim, which adds
# its own in firmware/simulation). Boards come from board/linux; no board/sim here.
rgbdmon_module(firmware_commands DEPS firmware_cycle firmware_console firmware_storage firmware_uplink board_linux hal_systemd hal_tls
               hal_import core_pipeline core_report core_matching core_fusion core_displacement core_analysis core_io
               firmware_config core_geometry core_common)
target_include_directories(firmware_commands PUBLIC ${CMAKE_BINARY_DIR}/generated)

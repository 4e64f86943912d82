# firmware/config: the appliance's configuration schema, loader and Config (docs/config.md)
# on core's INI syntax. The device sections are board/common/board_settings.hpp and
# hal/lvdt/lvdt_settings.hpp: header-only plain types, included without linking the board
# or the drivers (the fuzz build has neither).
rgbdmon_module(firmware_config DEPS core_config)

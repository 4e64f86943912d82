# core/config: the INI syntax only (ini_document); the appliance's schema is firmware/config.
rgbdmon_module(core_config DEPS core_common)

rgbdmon_module(hal_systemd DEPS hal_watchdog)

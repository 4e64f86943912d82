rgbdmon_module(hal_watchdog DEPS hal_device hal_clock)

rgbdmon_module(hal_clock DEPS hal_device)

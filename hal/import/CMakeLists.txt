rgbdmon_module(hal_import DEPS hal_instrument hal_clock core_io)

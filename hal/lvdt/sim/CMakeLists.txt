rgbdmon_module(hal_lvdt_sim DEPS hal_lvdt hal_lvdt_codec hal_serial_sim hal_serial Threads::Threads)

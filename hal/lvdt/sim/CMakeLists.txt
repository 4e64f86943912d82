rgbdmon_module(hal_lvdt_sim DEPS hal_lvdt hal_lvdt_codec hal_simline hal_serial Threads::Threads)

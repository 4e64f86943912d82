# board/common: the Board interface and the devices a board hands to the epoch cycle.
rgbdmon_module(board_common DEPS hal_clock hal_gpio hal_import hal_instrument hal_lvdt hal_watchdog hal_device)

# board/sim: the simulated board (board.conf, demo.conf beside it): the simulated devices on
# ptys and the scene renderer. Linked only into rgbdmon-sim and the tests, never the product.
rgbdmon_module(board_sim DEPS board_common board_linux hal_sim hal_serial_sim hal_gpio_sim hal_clock_sim hal_geocom hal_geocom_sim hal_import hal_instrument hal_lvdt hal_lvdt_sim hal_serial hal_clock)

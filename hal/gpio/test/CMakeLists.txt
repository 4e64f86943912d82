rgbdmon_test(hal_gpio_test SOURCES gpiod_line_test.cpp LIBS hal_gpio)

rgbdmon_test(config_test SOURCES config_test.cpp LIBS firmware_config)

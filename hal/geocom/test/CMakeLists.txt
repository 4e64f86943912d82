rgbdmon_test(hal_geocom_codec_test SOURCES geocom_codec_test.cpp LIBS hal_geocom_codec)
rgbdmon_test(hal_geocom_test SOURCES geocom_instrument_test.cpp geocom_ftr_test.cpp
             LIBS hal_geocom hal_geocom_sim hal_serial hal_clock rgbdmon_pty_serial_shim)

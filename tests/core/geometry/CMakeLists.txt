rgbdmon_test(geometry_test SOURCES geometry_test.cpp LIBS core_geometry)
rgbdmon_test(station_check_test SOURCES station_check_test.cpp LIBS core_geometry)

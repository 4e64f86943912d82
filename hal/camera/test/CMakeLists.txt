rgbdmon_test(hal_camera_test SOURCES camera_test.cpp LIBS hal_camera)

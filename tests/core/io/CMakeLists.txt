rgbdmon_test(io_test SOURCES json_test.cpp epoch_meta_test.cpp point_cloud_test.cpp las_test.cpp e57_test.cpp cloud_progress_test.cpp LIBS core_io)

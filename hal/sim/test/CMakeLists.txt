rgbdmon_test(sim_test SOURCES beam_test.cpp render_scan_test.cpp bundle_test.cpp LIBS hal_sim core_io core_geometry core_common)

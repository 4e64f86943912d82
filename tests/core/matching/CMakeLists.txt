rgbdmon_test(matching_test SOURCES matching_test.cpp fixtures_test.cpp consistency_test.cpp wide_baseline_test.cpp sinusoid_test.cpp LIBS core_matching)

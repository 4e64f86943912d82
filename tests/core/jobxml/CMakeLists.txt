rgbdmon_test(jobxml_test SOURCES jobxml_test.cpp LIBS core_io)

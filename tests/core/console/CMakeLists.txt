rgbdmon_test(console_core_test SOURCES pin_test.cpp line_editor_test.cpp line_editing_test.cpp command_table_test.cpp
             LIBS core_console)

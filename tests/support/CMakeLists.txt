# The test helpers every tree shares (one copy): temp_dir.hpp, read_text.hpp and
# notify_listener.hpp are header-only; the libc interposer that lets libserialport open
# ptys is an object library, linked (LIBS rgbdmon_pty_serial_shim) into the test
# executables that drive the production serial driver on a pty, never into a product.
add_library(rgbdmon_pty_serial_shim OBJECT pty_serial_shim.cpp)

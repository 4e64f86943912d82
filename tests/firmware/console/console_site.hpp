#pragma once
// The site file of a console test (tests/firmware/console, security, cycle): the test's own
// sections ([appliance], [station], [alarm] ...), then those every console test needs and
// none of them looks at (the capacities; instrument and LVDT on /dev/null; GPIO lines A to
// E), then [console] with pin_file = DATA/console.pin and the test's console keys. Every
// DATA in the text becomes data_dir.
#include <string>

namespace rgbdmon_test {

inline std::string console_site(const std::string& sections, const std::string& console_keys,
                                const std::string& data_dir) {
  std::string s = sections +
                  "[capacities]\nimage_width = 640\nimage_height = 480\nscan_points = 10000\nfeatures = 1000\n"
                  "[instrument]\npath = /dev/null\n[lvdt]\npath = /dev/null\n"
                  "[gpio]\ninstrument_power = A\nsensor_power = B\nstatus_led = C\nalarm_out = D\nwake_in = E\n"
                  "[console]\npin_file = DATA/console.pin\n" +
                  console_keys;
  for (size_t p = s.find("DATA"); p != std::string::npos; p = s.find("DATA", p + data_dir.size()))
    s.replace(p, 4, data_dir);
  return s;
}

}  // namespace rgbdmon_test

// GpiodLine (libgpiod 1.6) on the host, which has no GPIO chip (/dev/gpiochip* absent, no
// configfs for gpio-sim, no kernel modules for gpio-mockup): what the real library and kernel
// say about paths that are not GPIO chips. A missing chip is tested in
// hal/serial/test/serial_test.cpp (GpiodLine.MissingChipNamesChipAndLine). Not testable
// here: a line name that is not on a real chip, requests, set/get on real lines.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "hal/gpio/gpiod_line.hpp"
#include "tests/support/temp_dir.hpp"

namespace {

using hal::device::DeviceError;
using hal::gpio::Direction;
using hal::gpio::GpiodLine;

TEST(GpiodLine, CharacterDeviceThatIsNotAGpioChip) {
  // /dev/null is a character device; libgpiod checks its sysfs subsystem and refuses it.
  auto l = GpiodLine::open({"/dev/null", "STATUS_LED", Direction::Output, false, "rgbdmon-test"});
  ASSERT_FALSE(l);
  EXPECT_NE(l.message().find("GPIO chip \"/dev/null\" (for line \"STATUS_LED\")"), std::string::npos) << l.message();
}

TEST(GpiodLine, RegularFileIsNotAGpioChip) {
  rgbdmon_test::TempDir tmp;
  const std::string path = tmp.file("gpiochip0");
  std::ofstream(path).close();
  auto l = GpiodLine::open({path, "WAKE_IN", Direction::Input, false, "rgbdmon-test"});
  ASSERT_FALSE(l);
  EXPECT_NE(l.message().find(path), std::string::npos) << l.message();
  EXPECT_NE(l.message().find("WAKE_IN"), std::string::npos) << l.message();
}

TEST(GpiodLine, MissingChipPathIsNotFound) {
  rgbdmon_test::TempDir tmp;
  auto l = GpiodLine::open({tmp.file("gpiochip7"), "GPIO17", Direction::Output, false, "rgbdmon-test"});
  ASSERT_FALSE(l);
  EXPECT_EQ(l.code(), DeviceError::NotFound) << l.message();
  EXPECT_NE(l.message().find(tmp.file("gpiochip7")), std::string::npos) << l.message();
}

}  // namespace

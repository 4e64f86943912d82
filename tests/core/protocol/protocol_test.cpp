// core::protocol: what the device codecs share (CRCs). The codecs' own tests are in their
// components: hal/geocom/test (GeoCOM), hal/lvdt/test (Modbus RTU, the ASCII LVDT line).
#include <gtest/gtest.h>

#include "core/protocol/crc16.hpp"

using namespace core::protocol;

TEST(Crc16, CheckValues) {
  EXPECT_EQ(crc16_arc("123456789", 9), 0xBB3D);
  EXPECT_EQ(crc16_modbus("123456789", 9), 0x4B37);
}

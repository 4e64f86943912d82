// Secrets only in owner-only files: the device's TLS key and the console PIN hash are
// refused, with the path in the message, when group or others may read them or when
// another user owns them; `rgbdmon run` stops at start-up on such a key, naming it.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>

#include "firmware/console/pin_file.hpp"
#include "hal/tls/mbedtls_channel.hpp"
#include "temp_dir.hpp"
#include "tests/support/read_text.hpp"

namespace fs = std::filesystem;

namespace {

using rgbdmon_test::read_text;

hal::tls::TlsStatus configure_with_key(const fs::path& key) {
  hal::tls::MbedtlsChannel ch;
  return ch.configure({"/nonexistent/ca.crt", "/nonexistent/client.crt", key.string(), "localhost"});
}

}  // namespace

TEST(Secrets, TlsKeyReadableByGroupOrOthersIsRefusedWithItsPath) {
  TempDir dir("secrets-key");
  const fs::path key = dir.path / "device.key";
  std::ofstream(key) << "not a key, never printed\n";
  for (mode_t mode : {0640, 0604, 0660, 0644, 0666}) {
    ASSERT_EQ(::chmod(key.c_str(), mode), 0);
    auto st = configure_with_key(key);
    ASSERT_FALSE(st.ok()) << std::oct << mode;
    EXPECT_EQ(st.code(), hal::tls::TlsError::KeyPermissions) << st.message();
    EXPECT_NE(st.message().find(key.string()), std::string::npos) << st.message();
    EXPECT_EQ(st.message().find("never printed"), std::string::npos) << st.message();
  }
  ASSERT_EQ(::chmod(key.c_str(), 0600), 0);
  auto st = configure_with_key(key);  // past the permission check: now the CA file is missing
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.code(), hal::tls::TlsError::KeyPermissions) << st.message();
  EXPECT_NE(st.message().find("/nonexistent/ca.crt"), std::string::npos) << st.message();
}

TEST(Secrets, SecretsOwnedByAnotherUserAreRefused) {
  if (::geteuid() != 0) GTEST_SKIP() << "needs root to give a file to another user";
  TempDir dir("secrets-owner");
  const fs::path key = dir.path / "device.key";
  std::ofstream(key) << "x\n";
  ASSERT_EQ(::chmod(key.c_str(), 0600), 0);
  ASSERT_EQ(::chown(key.c_str(), 65534, 65534), 0);
  auto st = configure_with_key(key);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.code(), hal::tls::TlsError::KeyPermissions) << st.message();
  EXPECT_NE(st.message().find(key.string() + " is owned by uid 65534"), std::string::npos) << st.message();

  const fs::path pin = dir.path / "console.pin";
  ASSERT_TRUE(firmware::console::write_pin_file(pin, "2468"));
  ASSERT_EQ(::chown(pin.c_str(), 65534, 65534), 0);
  auto r = firmware::console::read_pin_file(pin);
  ASSERT_FALSE(r);
  EXPECT_NE(r.message().find(pin.string() + ": owned by uid 65534"), std::string::npos) << r.message();
}

TEST(Secrets, PinFileIsWrittenOwnerOnlyEvenUnderALooseUmask) {
  TempDir dir("secrets-pin");
  const fs::path pin = dir.path / "console.pin";
  const mode_t old = ::umask(0);
  auto st = firmware::console::write_pin_file(pin, "13579");
  ::umask(old);
  ASSERT_TRUE(st) << st.message();
  struct stat s{};
  ASSERT_EQ(::stat(pin.c_str(), &s), 0);
  EXPECT_EQ(s.st_mode & 0777, 0600u);
  EXPECT_EQ(read_text(pin).find("13579"), std::string::npos) << "the PIN itself is never stored";
}

TEST(Secrets, ApplianceStopsAtStartUpOnALooseKeyNamingIt) {
  const std::string bin = std::string(RGBDMON_BINARY_DIR) + "/bin/rgbdmon-sim";
  if (std::system((bin + " --version >/dev/null 2>&1").c_str()) != 0)
    GTEST_SKIP() << bin << " does not run on this host (a cross build under qemu)";
  TempDir dir("secrets-run");
  const fs::path key = dir.path / "device.key";
  std::ofstream(key) << "x\n";
  ASSERT_EQ(::chmod(key.c_str(), 0644), 0);
  std::string conf = read_text(fs::path(RGBDMON_SOURCE_DIR) / "board/sim/demo.conf");
  conf = std::regex_replace(conf, std::regex("\\[uplink\\][^\\[]*"),
                            "[uplink]\nhost = localhost\nport = 8883\nca = " + (dir.path / "ca.crt").string() +
                                "\ncert = " + (dir.path / "client.crt").string() + "\nkey = " + key.string() + "\n\n");
  std::ofstream(dir.path / "site.conf") << conf;
  const std::string cmd = bin + " run --board sim --config " + (dir.path / "site.conf").string() + " --data " +
                          (dir.path / "data").string() + " --epochs 1 >" + (dir.path / "run.log").string() + " 2>&1";
  const int rc = std::system(cmd.c_str());
  const std::string log = read_text(dir.path / "run.log");
  EXPECT_NE(rc, 0) << log;
  EXPECT_NE(log.find("tls: key file " + key.string() + " is accessible by group/others (mode 0644)"), std::string::npos)
      << log;
  EXPECT_EQ(log.find("epoch    1"), std::string::npos) << "no epoch may run with a loose key\n" << log;
}

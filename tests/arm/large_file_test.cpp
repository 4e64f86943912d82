// A file over 4 GiB (sparse: no disk space, no writing) is stat'ed with its true size, and
// MappedFile and the point-cloud reader refuse it by its size on a 32-bit target (it cannot
// be mapped into a 32-bit address space) instead of failing to stat it (EOVERFLOW, what a
// 32-bit off_t gives) or mapping a truncated length.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/io/mapped_file.hpp"
#include "core/io/point_cloud.hpp"
#include "tests/support/temp_dir.hpp"

namespace {

namespace fs = std::filesystem;

constexpr std::uintmax_t kSize = (std::uintmax_t(5) << 30) + 12345;  // 5 GiB and a bit

class LargeFile : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(tmp_.ok());
    path_ = tmp_.file("scan.ply");
    {
      std::ofstream f(path_);
      f << "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
           "property float z\nend_header\n0 0 0\n";
    }
    if (::truncate(path_.c_str(), off_t(kSize)) != 0)
      GTEST_SKIP() << path_ << ": cannot make a sparse file of " << kSize << " bytes here";
  }
  rgbdmon_test::TempDir tmp_;
  std::string path_;
};

TEST_F(LargeFile, IsStatedWithItsTrueSize) {
  struct stat st {};
  ASSERT_EQ(::stat(path_.c_str(), &st), 0) << path_ << ": " << std::strerror(errno);
  EXPECT_EQ(std::uintmax_t(st.st_size), kSize);
  std::error_code ec;
  EXPECT_EQ(fs::file_size(path_, ec), kSize) << ec.message();  // libstdc++'s own stat
}

TEST_F(LargeFile, IsRefusedByItsSizeWhereItCannotBeMapped) {
  if (sizeof(std::size_t) > 4)
    GTEST_SKIP() << "64-bit target: the file would be mapped (and MAP_POPULATE would read 5 GiB)";
  core::io::MappedFile m;
  auto st = m.open(path_);
  ASSERT_FALSE(st);
  EXPECT_EQ(st.code(), core::io::IoError::Unreadable);
  EXPECT_NE(st.message().find(path_ + ": " + std::to_string(kSize) + " bytes do not fit"), std::string::npos)
      << st.message();

  core::io::PointCloud cloud(16);
  auto rs = core::io::read_point_cloud(path_, cloud);
  ASSERT_FALSE(rs);
  EXPECT_NE(rs.message().find("do not fit this target's address space"), std::string::npos) << rs.message();
  EXPECT_EQ(cloud.points.size(), 0u);
}

}  // namespace

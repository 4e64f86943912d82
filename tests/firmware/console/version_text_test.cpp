// The version line (issue 15: `status` and `rgbdmon --version` say the commit): the
// generated commit is the checkout's (git's short hash, -dirty when tracked files differ),
// and cmake/BuildCommit.cmake gives "unknown" without git, rewrites its header only when
// the text changes (an unchanged commit rebuilds nothing).
#include <gtest/gtest.h>
#include <fcntl.h>
#include <sys/stat.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "firmware/console/version_text.hpp"
#include "tests/support/temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
using firmware::console::build_commit;
using firmware::console::version_text;

// Runs `cmd` in a shell; its stdout and exit status.
std::pair<std::string, int> shell(const std::string& cmd) {
  std::string out;
  FILE* p = ::popen((cmd + " 2>/dev/null").c_str(), "r");
  if (!p) return {"", -1};
  char buf[256];
  for (size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
  const int rc = ::pclose(p);
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return {out, rc};
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(VersionText, NamesTheVersionTheCommitAndTheBuild) {
  const std::string commit = build_commit();
  EXPECT_TRUE(std::regex_match(commit, std::regex("([0-9a-f]{7,40}(-dirty)?|unknown)"))) << commit;
  const std::string v = version_text();
  EXPECT_TRUE(std::regex_match(v, std::regex("[0-9]+\\.[0-9]+\\.[0-9]+ " + commit + " \\(.+, .+, .+\\)"))) << v;
  EXPECT_LE(v.size(), 58u) << "status's value column (22 of 80): " << v;
  // Built from this checkout: a commit of its history (HEAD itself, or an earlier one when
  // something was committed after the build and the tests run without a rebuild).
  auto [head, rc] = shell("git -C '" RGBDMON_SOURCE_DIR "' rev-parse --short=7 HEAD");
  if (rc != 0 || head.empty()) GTEST_SKIP() << "no git checkout at " RGBDMON_SOURCE_DIR;
  const std::string hash = commit.substr(0, commit.find('-'));
  ASSERT_NE(hash, "unknown") << "a git checkout gives a hash";
  EXPECT_EQ(shell("git -C '" RGBDMON_SOURCE_DIR "' merge-base --is-ancestor " + hash + " HEAD").second, 0)
      << hash << " is not in the history of HEAD " << head;
}

TEST(VersionText, TheScriptSaysUnknownWithoutGitAndRewritesOnlyOnChange) {
  if (shell("cmake --version").second != 0 || shell("git --version").second != 0)
    GTEST_SKIP() << "cmake or git not on PATH";
  rgbdmon_test::TempDir tmp;
  const std::string src = tmp.file("src"), header = tmp.file("build_commit.hpp");
  fs::create_directories(src);
  const std::string run = "cmake -DSOURCE_DIR='" + src + "' -DOUTPUT='" + header + "' -P '" RGBDMON_SOURCE_DIR
                          "/cmake/BuildCommit.cmake'";
  // A source tarball: no repository (the temp dir is in none).
  ASSERT_EQ(shell(run).second, 0);
  EXPECT_NE(read(header).find("kCommit = \"unknown\";"), std::string::npos) << read(header);

  // A checkout: the commit's short hash; then a changed tracked file makes it -dirty.
  const std::string git = "git -C '" + src + "' -c user.name=t -c user.email=t@t -c commit.gpgsign=false ";
  std::ofstream(src + "/a.txt") << "one\n";
  ASSERT_EQ(shell(git + "init -q && " + git + "add a.txt && " + git + "commit -q -m one").second, 0);
  const auto [hash, hrc] = shell(git + "rev-parse --short=7 HEAD");
  ASSERT_EQ(hrc, 0);
  ASSERT_EQ(shell(run).second, 0);
  EXPECT_NE(read(header).find("kCommit = \"" + hash + "\";"), std::string::npos) << read(header);
  std::ofstream(src + "/untracked.txt") << "not counted\n";
  ASSERT_EQ(shell(run).second, 0);
  EXPECT_NE(read(header).find("kCommit = \"" + hash + "\";"), std::string::npos) << "untracked files do not count";

  // Unchanged text: the file is not rewritten (its modification time stays).
  struct stat before {};
  ASSERT_EQ(::stat(header.c_str(), &before), 0);
  const timespec old{1000000000, 0};
  const timespec times[2] = {old, old};
  ASSERT_EQ(::utimensat(AT_FDCWD, header.c_str(), times, 0), 0);
  ASSERT_EQ(shell(run).second, 0);
  struct stat after {};
  ASSERT_EQ(::stat(header.c_str(), &after), 0);
  EXPECT_EQ(after.st_mtim.tv_sec, old.tv_sec) << "rewritten although its text did not change";

  std::ofstream(src + "/a.txt") << "two\n";
  ASSERT_EQ(shell(run).second, 0);
  EXPECT_NE(read(header).find("kCommit = \"" + hash + "-dirty\";"), std::string::npos) << read(header);
}

}  // namespace

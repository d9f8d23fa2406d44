// Helpers shared by the tests: per-test scratch folders (every test module) and the
// end-to-end CLI tests (tests/*_cli_test.cc). Header only, tests only; not installed.
#pragma once

#include <stdlib.h>
#include <sys/mount.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace cosim::test {

// A fresh, empty folder for the scratch files of one test, under the system temp folder
// ($TMPDIR, else /tmp): <tmp>/cosim_<Suite>.<Test>_XXXXXX. Removed with everything in it
// when the object goes out of scope, unless the test failed (then it is kept for
// inspection and its path printed) or COSIM_KEEP_TEST_FILES is set. Tests never write into
// the build folder.
class ScratchDir {
 public:
  ScratchDir() {
    std::string tag = "test";
    if (const auto* info = ::testing::UnitTest::GetInstance()->current_test_info())
      tag = std::string(info->test_suite_name()) + "." + info->name();
    for (char& c : tag)
      if (c == '/' || c == ' ') c = '_';
    std::string t = (std::filesystem::temp_directory_path() / ("cosim_" + tag + "_XXXXXX")).string();
    if (!mkdtemp(t.data())) throw std::runtime_error("ScratchDir: mkdtemp failed for " + t);
    path_ = t;
  }
  ~ScratchDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    if (std::getenv("COSIM_KEEP_TEST_FILES") || (info && info->result()->Failed())) {
      std::fprintf(stderr, "test files kept in %s\n", path_.c_str());
      return;
    }
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  const std::string& path() const { return path_; }
  // path() + "/" + name
  std::string operator/(const std::string& name) const { return path_ + "/" + name; }
  // An emptied sub-folder path()/name (created).
  std::string Sub(const std::string& name) const {
    const std::string d = path_ + "/" + name;
    std::filesystem::remove_all(d);
    std::filesystem::create_directories(d);
    return d;
  }

 private:
  std::string path_;
};

// A small tmpfs mounted on a fresh folder (for disk-full and read-only tests): needs root
// with mount rights; mounted() is false otherwise (tests then GTEST_SKIP with a message).
// Unmounted when the object goes out of scope.
class TmpfsMount {
 public:
  // `options`: e.g. "size=64k" or "size=64k,ro".
  explicit TmpfsMount(const std::string& options) : dir_(scratch_.Sub("mnt")) {
    mounted_ = ::mount("tmpfs", dir_.c_str(), "tmpfs", 0, options.c_str()) == 0;
  }
  ~TmpfsMount() {
    if (mounted_) ::umount(dir_.c_str());
  }
  TmpfsMount(const TmpfsMount&) = delete;
  TmpfsMount& operator=(const TmpfsMount&) = delete;
  bool mounted() const { return mounted_; }
  const std::string& path() const { return dir_; }
  std::string operator/(const std::string& name) const { return dir_ + "/" + name; }

 private:
  ScratchDir scratch_;
  std::string dir_;
  bool mounted_ = false;
};

// The whole file ("" if it cannot be read).
inline std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Runs a shell command line; returns its exit status (-1 if it did not exit).
inline int Shell(const std::string& cmd) {
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

}  // namespace cosim::test

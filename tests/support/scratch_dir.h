#pragma once
// A fresh, empty temporary folder for the running test, removed when it goes out of scope.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <iostream>
#include <string>

namespace farm::test {

// Named after the test and the process (tests run in parallel under ctest -j), so a kept folder
// says where it came from. A failed test keeps its folder, to be looked at, and says where it
// is (a test that throws, too: gtest records that failure only after the folder's destructor
// ran); FARM_KEEP_TEST_DIRS keeps every folder.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& prefix) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string test = info ? std::string(info->test_suite_name()) + "_" + info->name() : "no_test";
    std::replace(test.begin(), test.end(), '/', '_');  // parameterised names hold slashes
    path_ = std::filesystem::temp_directory_path() /
            ("farm_" + prefix + "_" + test + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    if (::testing::Test::HasFailure() || std::uncaught_exceptions() > 0 ||
        std::getenv("FARM_KEEP_TEST_DIRS")) {
      std::cerr << "kept the test's folder " << path_ << "\n";
      return;
    }
    std::error_code ignored;  // a destructor must not throw; a leftover folder is harmless
    std::filesystem::remove_all(path_, ignored);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace farm::test

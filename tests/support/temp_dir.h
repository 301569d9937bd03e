// A fresh temporary folder per test, named after the test and the process (ctest runs tests in
// parallel, and two people may run the suite at once).
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

namespace flurry::test {

class TempDirTest : public testing::Test {
 protected:
  void SetUp() override {
    const testing::TestInfo* info = testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           (std::string("flurry-") + info->test_suite_name() + "." + info->name() + "-" +
            std::to_string(getpid()));  // two test runs at once must not share a folder
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

}  // namespace flurry::test

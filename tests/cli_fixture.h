// Shared fixture of the tests that run the pistonopt executable: a private
// temporary directory per test and a runner capturing stdout, stderr and the
// exit code.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace pistonopt_test {

namespace fs = std::filesystem;

inline const fs::path kSourceDir = PISTONOPT_SOURCE_DIR;

// Single-quotes a word for /bin/sh.
inline std::string quote(const std::string& text) {
  std::string out = "'";
  for (const char c : text) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

inline std::string read(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

class CliFixture : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("pistonopt_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_suite()->name()) + "_" +
            std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
  }

  // Runs "pistonopt ARGS" with stdout/stderr captured; returns the exit code.
  // prefix: a command the binary runs under (e.g. "timeout 60 ").
  int run(const std::string& args, const std::string& prefix = "") {
    const std::string command = prefix + quote(PISTONOPT_BINARY) + " " + args + " > " +
                                quote((dir_ / "stdout").string()) + " 2> " +
                                quote((dir_ / "stderr").string());
    const int status = std::system(command.c_str());
    stdout_ = read(dir_ / "stdout");
    stderr_ = read(dir_ / "stderr");
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  fs::path dir_;
  std::string stdout_;
  std::string stderr_;
};

}  // namespace pistonopt_test

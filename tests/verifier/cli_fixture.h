#pragma once
// The command-line tests' fixture (cli_test.cc, hostile_cli_test.cc): a
// folder of its own per test, the binary run as a user would run it.
#include <unistd.h>

#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/run_command.h"

namespace apverify::verifier {

// A directory of its own for each test, removed afterwards.
class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           ("apverify_cli_test_" + std::to_string(::getpid()) + "_" + info->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ignored;
    std::filesystem::remove_all(dir_, ignored);
  }

  // Runs `apverify ARGS` (ARGS as a shell would split them), capturing stdout
  // and stderr.
  test::CommandResult Apverify(const std::string& args) const {
    return test::RunCommand(std::string("'") + APVERIFY_BIN + "' " + args,
                            (dir_ / "stderr.txt").string());
  }

  // stdout parsed as JSON (a failed expectation and null if it is not JSON).
  static nlohmann::json ParseJson(const test::CommandResult& r) {
    try {
      return nlohmann::json::parse(r.out);
    } catch (const nlohmann::json::exception& e) {
      ADD_FAILURE() << "not JSON (" << e.what() << "):\n" << r.out << "\nstderr:\n" << r.err;
      return nlohmann::json();
    }
  }

  static std::string Shipped() { return std::string(APVERIFY_DATA_DIR) + "/m545.yaml"; }

  std::filesystem::path dir_;
};

}  // namespace apverify::verifier

// SPDX-License-Identifier: MIT
// Runs a program as a child process for the tests that drive real executables (the frep CLI):
// its exit code and what it wrote to stdout and stderr.
#pragma once

#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

extern char** environ;

namespace frep::test {

struct Outcome {
  int code = -1;  ///< exit status; -1 when it did not start or did not exit normally
  std::string out, err;
};

/// The whole content of the file at `p` ("" when it cannot be read).
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Runs `program` with `args`, stdin from /dev/null, in the environment `envp` (default: ours).
/// stdout and stderr go through the files `scratch`.stdout/.stderr, removed afterwards.
inline Outcome run_program(const std::string& program, const std::vector<std::string>& args,
                           const std::filesystem::path& scratch, char** envp = environ) {
  const std::string out = scratch.string() + ".stdout", err = scratch.string() + ".stderr";
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  std::vector<std::string> argv_text{program};
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  Outcome r;
  const int spawned = posix_spawn(&pid, program.c_str(), &actions, nullptr, argv.data(), envp);
  posix_spawn_file_actions_destroy(&actions);
  EXPECT_EQ(spawned, 0) << "cannot run " << program;
  if (spawned != 0) return r;
  int status = 0;
  ::waitpid(pid, &status, 0);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

/// A fixture for tests that run the frep program: a fresh folder per test, named by `prefix`,
/// the process and the test (ctest runs tests in parallel processes), removed afterwards.
/// frep() captures the program's output next to the folder, so the folder holds only what the
/// program wrote.
class ProgramTest : public ::testing::Test {
 protected:
  explicit ProgramTest(std::string prefix) : prefix_(std::move(prefix)) {}
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           (prefix_ + "_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  /// Nothing written: the test's folder is still empty.
  bool folder_empty() const { return std::filesystem::is_empty(dir_); }
#ifdef FREP_EXECUTABLE
  /// Runs frep with `args` (no shell).
  Outcome frep(const std::vector<std::string>& args) const {
    return run_program(FREP_EXECUTABLE, args, dir_);
  }
#endif

  std::filesystem::path dir_;

 private:
  std::string prefix_;
};

}  // namespace frep::test

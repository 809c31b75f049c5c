#pragma once
// A command started in the background for the kill-and-resume tests: its
// pid, waiting for a file to show progress, and its exit.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <string>
#include <thread>

namespace apverify::test {

/// `command` run by /bin/sh in the background, stdout and stderr into
/// `log`.out and `log`.err: its pid.
inline pid_t StartInBackground(const std::string& command, const std::string& log) {
  const std::string cmd = "exec " + command + " >'" + log + ".out' 2>'" + log + ".err'";
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return pid;
}

/// Polls `ready` every `poll_ms` until it holds (true) or `timeout_s` passes.
inline bool WaitFor(const std::function<bool()>& ready, double timeout_s, int poll_ms = 20) {
  const auto start = std::chrono::steady_clock::now();
  while (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() <
         timeout_s) {
    if (ready()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(poll_ms));
  }
  return false;
}

/// The exit code of `pid` (-1 if a signal ended it, then in *signal).
inline int WaitForExit(pid_t pid, int* signal = nullptr) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (signal) *signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace apverify::test

#pragma once

// A program run as a child process with its output captured in a log file, for the tests that
// stop the real commands part-way (SIGINT, SIGTERM, SIGKILL) and time how they end.

#include <chrono>
#include <csignal>
#include <fcntl.h>
#include <filesystem>
#include <optional>
#include <signal.h>
#include <spawn.h>
#include <string>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <vector>

#include <gtest/gtest.h>

#include <abcirl/core/atomic_file.h>

extern char** environ;

namespace abcirl::testing {

using Clock = std::chrono::steady_clock;

/// "Exit code" of a process that a signal killed: kKilledBySignal + the signal's number.
inline constexpr int kKilledBySignal = 1000;

class ChildProcess {
 public:
  /// Starts `words` (the program first) with stdout and stderr in `log`, in `folder` when given.
  ChildProcess(std::vector<std::string> words, std::filesystem::path log,
               const std::filesystem::path& folder = {})
      : log_(std::move(log)) {
    std::vector<char*> argv;
    for (std::string& word : words) argv.push_back(word.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    if (!folder.empty()) posix_spawn_file_actions_addchdir_np(&actions, folder.c_str());
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, log_.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, STDERR_FILENO, STDOUT_FILENO);
    // Whatever the test runner blocks or ignores, the child must receive the signals we send.
    posix_spawnattr_t attributes;
    posix_spawnattr_init(&attributes);
    sigset_t none;
    sigemptyset(&none);
    sigset_t interrupts;
    sigemptyset(&interrupts);
    sigaddset(&interrupts, SIGINT);
    sigaddset(&interrupts, SIGTERM);
    posix_spawnattr_setsigmask(&attributes, &none);
    posix_spawnattr_setsigdefault(&attributes, &interrupts);
    posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
    const int error = posix_spawn(&pid_, argv[0], &actions, &attributes, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    posix_spawnattr_destroy(&attributes);
    if (error != 0) {
      pid_ = -1;
      ADD_FAILURE() << "cannot start " << words.front() << ": error " << error;
    }
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ~ChildProcess() {
    if (pid_ > 0 && !exit_code_) {
      ::kill(pid_, SIGKILL);
      int status = 0;
      ::waitpid(pid_, &status, 0);
    }
  }

  /// True while the process runs; records its exit once it has ended.
  bool running() {
    if (pid_ <= 0 || exit_code_) return false;
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) != pid_) return true;
    // Not the shell's 128 + n: a process that did not handle SIGINT would then "exit" with 130.
    exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : kKilledBySignal + WTERMSIG(status);
    return false;
  }

  void send(int signal) const { ::kill(pid_, signal); }

  /// The exit code (kKilledBySignal + n when killed by signal n), or -1 when it is still running
  /// at `deadline` (it is then killed by the destructor).
  int wait(Clock::time_point deadline) {
    while (running()) {
      if (Clock::now() > deadline) return -1;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return exit_code_.value_or(-1);
  }

  std::string log() const {
    return std::filesystem::exists(log_) ? read_file(log_) : std::string();
  }

 private:
  std::filesystem::path log_;
  pid_t pid_ = -1;
  std::optional<int> exit_code_;
};

}  // namespace abcirl::testing

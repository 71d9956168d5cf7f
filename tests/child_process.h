// Runs the pistonopt executable as a real child process that a test can signal
// (SIGKILL, SIGINT) while it works: fork + exec with stdout and stderr sent to
// files, and a wait with a time limit.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

namespace pistonopt_test {

struct ChildExit {
  bool exited = false;  // exited normally with `code`
  int code = -1;
  int signal = 0;          // the signal that ended it, if not exited
  bool timed_out = false;  // still running after the limit (then killed)
};

class ChildProcess {
 public:
  // Starts PISTONOPT_BINARY with args; stdout and stderr go to the two files.
  ChildProcess(const std::vector<std::string>& args, const std::filesystem::path& out,
               const std::filesystem::path& err) {
    std::vector<std::string> words = {PISTONOPT_BINARY};
    words.insert(words.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& word : words) argv.push_back(word.data());
    argv.push_back(nullptr);
    const std::string out_name = out.string();
    const std::string err_name = err.string();
    pid_ = ::fork();
    if (pid_ == 0) {
      const int o = ::open(out_name.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int e = ::open(err_name.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (o < 0 || e < 0 || ::dup2(o, 1) < 0 || ::dup2(e, 2) < 0) ::_exit(126);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ~ChildProcess() {
    if (pid_ > 0 && !reaped_) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }

  bool started() const { return pid_ > 0; }
  void signal(int sig) const { ::kill(pid_, sig); }

  // True once the child has ended (and reaps it); `exit` then says how.
  bool poll() {
    if (reaped_) return true;
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) != pid_) return false;
    reaped_ = true;
    exit_.exited = WIFEXITED(status);
    exit_.code = exit_.exited ? WEXITSTATUS(status) : -1;
    exit_.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
    return true;
  }

  // Waits up to limit_s seconds; a child still running is killed and reported
  // as timed out.
  ChildExit wait(double limit_s) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(limit_s);
    while (!poll()) {
      if (std::chrono::steady_clock::now() > end) {
        ::kill(pid_, SIGKILL);
        ::waitpid(pid_, nullptr, 0);
        reaped_ = true;
        exit_ = ChildExit{};
        exit_.timed_out = true;
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return exit_;
  }

 private:
  pid_t pid_ = -1;
  bool reaped_ = false;
  ChildExit exit_;
};

// Data rows of a CSV file (lines after the header; a last line cut short counts).
inline int csv_row_count(const std::filesystem::path& path) {
  std::ifstream in(path);
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  return static_cast<int>(std::count(text.begin(), text.end(), '\n')) - 1;
}

// Starts `args`, waits (at most limit_s) until `history` has at least `rows`
// rows, waits `delay_ms` more and sends `sig`; returns how the run ended.
inline ChildExit interrupt_after_rows(const std::vector<std::string>& args,
                                      const std::filesystem::path& out,
                                      const std::filesystem::path& err,
                                      const std::filesystem::path& history, int rows, int delay_ms,
                                      int sig, double limit_s) {
  ChildProcess child(args, out, err);
  const auto limit = std::chrono::steady_clock::now() + std::chrono::duration<double>(limit_s);
  while (!child.poll() && std::chrono::steady_clock::now() < limit) {
    std::error_code ec;
    if (std::filesystem::exists(history, ec) && csv_row_count(history) >= rows) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
  child.signal(sig);
  return child.wait(limit_s);
}

}  // namespace pistonopt_test

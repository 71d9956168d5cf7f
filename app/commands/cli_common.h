// What the commands of the command line share: exit codes, the checks of
// --out and --resume, Ctrl-C handling and time on the terminal.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "app/optimise_config.h"

namespace pistonopt::cli {

constexpr int kExitOk = 0;
constexpr int kExitError = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitNotConverged = 3;

// Checks --out and the options that need it; prints the error and returns false.
bool check_out_dir(const std::string& out, bool plot);

// "42 s" or "3 min 05 s".
std::string seconds_text(double seconds);

// --resume: the history must exist and belong to the file's design variables.
// Checked before anything runs so that a history that does not fit is bad
// input (exit 2, nothing written); the run reads it again. Prints the error.
bool resumable(const std::filesystem::path& history, const OptimiseConfig& config);

// Checks --out, --plot and --resume (which continues DIR/history_name) and
// loads the optimisation file; prints the error and returns nullopt when bad.
std::optional<OptimiseConfig> load_run_file(const std::string& path,
                                            const std::vector<std::string>& sets,
                                            const std::string& out, bool plot, bool resume,
                                            const char* history_name);

// While alive, the first Ctrl-C (SIGINT) or SIGTERM sets interrupted() (the run
// stops at its next evaluation and the results so far are reported); a second
// one kills as usual.
class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;
};
bool interrupted();

// One run per --out directory. acquire() creates DIR and takes an exclusive
// lock (flock) on DIR/.pistonopt.lock, writing the run's process id into it;
// when another live run holds it, prints the error naming that process and
// returns false (exit code 2). The kernel drops the lock when a process ends,
// however it ends, so a lock left by a killed run is simply taken over. The
// lock is held until the object is destroyed, which removes the file.
class OutDirLock {
 public:
  OutDirLock() = default;
  ~OutDirLock();
  OutDirLock(const OutDirLock&) = delete;
  OutDirLock& operator=(const OutDirLock&) = delete;
  bool acquire(const std::string& out);

 private:
  int fd_ = -1;
  std::filesystem::path path_;
};

}  // namespace pistonopt::cli

#include "app/cluster/ranks.h"

#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <mutex>
#include <thread>
#include <vector>

#include "app/cluster/mpi_plugin.h"
#include "app/install_dirs.h"
#include "optim/plugin_loading.h"

namespace pistonopt::cluster {
namespace {
namespace fs = std::filesystem;

constexpr const char* kPluginName = "libpistonopt_mpi.so";

struct Job {
  const PistonoptMpiPlugin* mpi = nullptr;  // null outside an MPI job
  int rank = 0;
  int ranks = 1;
  std::mutex lock;  // MPI_THREAD_SERIALIZED: one call at a time
};

Job& job() {
  static Job j;
  return j;
}

// PISTONOPT_MPI_PLUGIN, else beside the executable (the build tree), else
// where an installed tree has it (LIBDIR/pistonopt, app/install_dirs.h).
std::vector<fs::path> plugin_candidates() {
  std::vector<fs::path> paths;
  if (const char* given = std::getenv("PISTONOPT_MPI_PLUGIN")) paths.emplace_back(given);
  const std::vector<fs::path> places = plugin_places(kPluginName);
  paths.insert(paths.end(), places.begin(), places.end());
  return paths;
}

std::optional<fs::path> plugin_path() { return first_existing(plugin_candidates()); }

const PistonoptMpiPlugin* load_plugin() {
  const std::optional<fs::path> path = plugin_path();
  if (!path) {
    throw ClusterError("started by an MPI launcher (" + launcher_variable().value_or("?") +
                       ") but this pistonopt has no MPI plug-in (looked for " +
                       joined(plugin_candidates()) +
                       "): build it with Open MPI installed (libopenmpi-dev) or run without "
                       "mpirun");
  }
  using Entry = const PistonoptMpiPlugin* (*)();
  Entry entry = nullptr;
  try {
    entry =
        reinterpret_cast<Entry>(plugin_entry(*path, "pistonopt_mpi_plugin", SymbolScope::global));
  } catch (const std::runtime_error& e) {
    throw ClusterError(e.what());
  }
  const PistonoptMpiPlugin* plugin = entry();
  if (plugin == nullptr || plugin->abi_version != kPistonoptMpiAbi) {
    throw ClusterError("the MPI plug-in " + path->string() +
                       " belongs to another build of pistonopt (rebuild it)");
  }
  return plugin;
}

void check(int code, const char* what) {
  if (code != 0)
    throw ClusterError(std::string("MPI ") + what + " failed (code " + std::to_string(code) + ")");
}

}  // namespace

std::optional<std::string> launcher_variable() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"}) {
    if (const char* value = std::getenv(name)) return std::string(name) + "=" + value;
  }
  return std::nullopt;
}

Session::Session(int& argc, char**& argv) {
  if (!launcher_variable()) {
    // srun without an MPI plug-in starts independent copies: each would run
    // the whole command.
    const char* tasks = std::getenv("SLURM_NTASKS");
    if (std::getenv("SLURM_PROCID") != nullptr && tasks != nullptr && std::atoi(tasks) > 1) {
      throw ClusterError(std::string("started by srun as one of SLURM_NTASKS=") + tasks +
                         " tasks without MPI (no PMIx or PMI rank variable): run srun --mpi=pmix, "
                         "or one task");
    }
    return;
  }
  Job& j = job();
  const PistonoptMpiPlugin* plugin = load_plugin();
  char error[256] = {};
  if (plugin->start(&argc, &argv, &j.rank, &j.ranks, error, sizeof error) != 0) {
    throw ClusterError(error);
  }
  j.mpi = plugin;
}

Session::~Session() {
  Job& j = job();
  if (j.mpi != nullptr) j.mpi->finish();
  j.mpi = nullptr;
  j.rank = 0;
  j.ranks = 1;
}

int rank() { return job().rank; }
int ranks() { return job().ranks; }

std::string mpi_library() {
  Job& j = job();
  if (j.mpi == nullptr) return "";
  char text[512] = {};
  j.mpi->library(text, sizeof text);
  std::string version(text);
  while (!version.empty() && (version.back() == '\n' || version.back() == ' ')) version.pop_back();
  return version;
}

std::optional<std::string> mpi_plugin_file() {
  const std::optional<fs::path> path = plugin_path();
  if (!path) return std::nullopt;
  return fs::weakly_canonical(*path).string();
}

void send(int to, int tag, const std::string& bytes) {
  Job& j = job();
  if (bytes.size() > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
    throw ClusterError("MPI message of " + std::to_string(bytes.size()) + " bytes (at most 2 GiB)");
  }
  const std::lock_guard<std::mutex> guard(j.lock);
  check(j.mpi->send(to, tag, bytes.data(), static_cast<int>(bytes.size())), "send");
}

std::optional<Message> take(int from, int tag) {
  Job& j = job();
  const std::lock_guard<std::mutex> guard(j.lock);
  int found = 0;
  int size = 0;
  Message m;
  check(j.mpi->probe(from, tag, &found, &m.source, &m.tag, &size), "probe");
  if (found == 0) return std::nullopt;
  m.bytes.assign(static_cast<std::size_t>(size), '\0');
  check(j.mpi->receive(m.source, m.tag, m.bytes.data(), size), "receive");
  return m;
}

Message wait_for(int from, int tag, int poll_us) {
  for (;;) {
    if (std::optional<Message> m = take(from, tag)) return std::move(*m);
    std::this_thread::sleep_for(std::chrono::microseconds(poll_us));
  }
}

void abort_all(int code) {
  Job& j = job();
  if (j.mpi != nullptr) j.mpi->abort_all(code);
  std::_Exit(code);
}

}  // namespace pistonopt::cluster

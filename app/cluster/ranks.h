// The MPI job a process belongs to. A process started by an MPI launcher
// (mpirun or mpiexec of Open MPI, srun, or any launcher that sets PMIx's or
// PMI's rank variables) loads the MPI plug-in (app/cluster/mpi_plugin.h) and
// initialises MPI; any other process is a job of one rank and never touches
// the MPI libraries.
//
// Rank 0 runs the command as usual and writes every output; the other ranks
// serve it evaluations (app/cluster/pool.h).
#pragma once

#include <optional>
#include <stdexcept>
#include <string>

namespace pistonopt::cluster {

class ClusterError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The launcher's variable that says this process is one rank of an MPI job
// ("OMPI_COMM_WORLD_SIZE=4"), if any.
std::optional<std::string> launcher_variable();

// While alive, this process's place in the MPI job (MPI initialised at
// construction when a launcher started it, finalised at destruction). Throws
// ClusterError when a launcher started it but MPI cannot be used: this build
// has no MPI plug-in, the plug-in does not load, or MPI_Init fails.
class Session {
 public:
  Session(int& argc, char**& argv);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
};

int rank();   // 0 outside an MPI job
int ranks();  // 1 outside an MPI job
// "Open MPI v4.1.4, ..." in an MPI job, otherwise empty.
std::string mpi_library();
// The MPI plug-in this process would load, if there is one.
std::optional<std::string> mpi_plugin_file();

// Point-to-point messages of MPI_COMM_WORLD, each call under one lock (the
// ranks' threads share it). Throws ClusterError on an MPI error.
void send(int to, int tag, const std::string& bytes);
// Probe and receive under one lock: the message itself if one was waiting
// (no other thread can take it in between).
struct Message {
  int source = 0;
  int tag = 0;
  std::string bytes;
};
std::optional<Message> take(int from, int tag);
// Blocks (polling every `poll_us` microseconds) until a message from `from`
// with `tag` arrives, and receives it.
Message wait_for(int from, int tag, int poll_us = 200);
// Ends every rank of the job (after a failure rank 0 cannot report otherwise).
[[noreturn]] void abort_all(int code);

}  // namespace pistonopt::cluster

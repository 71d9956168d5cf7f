// The MPI plug-in (app/cluster/mpi_plugin.h): thin wrappers over the MPI C API.
#include "app/cluster/mpi_plugin.h"

#include <mpi.h>

#include <cstdio>
#include <cstring>

namespace {

int start(int* argc, char*** argv, int* rank, int* size, char* error, int capacity) {
  int provided = 0;
  int code = MPI_Init_thread(argc, argv, MPI_THREAD_SERIALIZED, &provided);
  if (code != MPI_SUCCESS) {
    std::snprintf(error, static_cast<std::size_t>(capacity), "MPI_Init_thread failed (code %d)",
                  code);
    return code;
  }
  if (provided < MPI_THREAD_SERIALIZED) {
    std::snprintf(error, static_cast<std::size_t>(capacity),
                  "the MPI library gives thread support level %d; pistonopt needs "
                  "MPI_THREAD_SERIALIZED (%d) or more",
                  provided, MPI_THREAD_SERIALIZED);
    MPI_Finalize();
    return MPI_ERR_OTHER;
  }
  MPI_Comm_rank(MPI_COMM_WORLD, rank);
  return MPI_Comm_size(MPI_COMM_WORLD, size);
}

int finish() { return MPI_Finalize(); }

int send(int to, int tag, const char* bytes, int size) {
  return MPI_Send(bytes, size, MPI_BYTE, to, tag, MPI_COMM_WORLD);
}

int probe(int from, int tag, int* found, int* source, int* found_tag, int* size) {
  MPI_Status status;
  const int code = MPI_Iprobe(from < 0 ? MPI_ANY_SOURCE : from, tag < 0 ? MPI_ANY_TAG : tag,
                              MPI_COMM_WORLD, found, &status);
  if (code != MPI_SUCCESS || *found == 0) return code;
  *source = status.MPI_SOURCE;
  *found_tag = status.MPI_TAG;
  return MPI_Get_count(&status, MPI_BYTE, size);
}

int receive(int from, int tag, char* bytes, int size) {
  return MPI_Recv(bytes, size, MPI_BYTE, from, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
}

void abort_all(int code) { MPI_Abort(MPI_COMM_WORLD, code); }

void library(char* text, int capacity) {
  char version[MPI_MAX_LIBRARY_VERSION_STRING] = {};
  int length = 0;
  MPI_Get_library_version(version, &length);
  std::snprintf(text, static_cast<std::size_t>(capacity), "%s", version);
}

const PistonoptMpiPlugin kPlugin = {kPistonoptMpiAbi, start,     finish, send, probe,
                                    receive,          abort_all, library};

}  // namespace

extern "C" __attribute__((visibility("default"))) const PistonoptMpiPlugin* pistonopt_mpi_plugin() {
  return &kPlugin;
}

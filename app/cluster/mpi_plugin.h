// The functions of the MPI library pistonopt uses, behind a plain C table. They
// live in a plug-in (libpistonopt_mpi.so, app/cluster/mpi_plugin.cc, built when
// CMake finds MPI) that app/cluster/ranks.cc loads only when the process was
// started by an MPI launcher: a run without mpirun does not load or relocate
// the MPI libraries at all.
//
// Every function but start is called under one lock (MPI_THREAD_SERIALIZED).
// They return 0 on success, or an MPI error code.
#pragma once

extern "C" {

struct PistonoptMpiPlugin {
  int abi_version;  // kPistonoptMpiAbi of the plug-in's build
  // MPI_Init_thread asking for MPI_THREAD_SERIALIZED; the rank and the size of
  // MPI_COMM_WORLD. On failure, the reason in error[capacity].
  int (*start)(int* argc, char*** argv, int* rank, int* size, char* error, int capacity);
  int (*finish)(void);
  int (*send)(int to, int tag, const char* bytes, int size);
  // Whether a message from `from` (-1: any rank) with `tag` (-1: any tag) is
  // waiting, without receiving it: *found 1 or 0, and its source, tag and size.
  int (*probe)(int from, int tag, int* found, int* source, int* found_tag, int* size);
  int (*receive)(int from, int tag, char* bytes, int size);
  void (*abort_all)(int code);  // MPI_Abort(MPI_COMM_WORLD, code)
  // MPI_Get_library_version's text (e.g. "Open MPI v4.1.4, ...").
  void (*library)(char* text, int capacity);
};

// The plug-in's one exported symbol.
const PistonoptMpiPlugin* pistonopt_mpi_plugin(void);
}

constexpr int kPistonoptMpiAbi = 1;

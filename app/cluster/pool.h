// The evaluations of one run spread over the ranks of an MPI job. Every rank
// runs the same command on the same files; rank 0 runs it as usual (driver,
// outputs) and hands each evaluation to a free slot: one of its own threads or
// a slot of another rank, which runs the same evaluation (the same evaluator of
// the same inputs) and sends back its result's bytes (app/cluster/wire.h).
// The result of an evaluation depends on its request only, not on the rank
// that ran it, so a run's figures are those of the threaded run.
//
// The protocol, on MPI_COMM_WORLD:
//   worker -> 0  hello: its slots and the signature of what it evaluates
//                (the run's fingerprint), or why it cannot take part;
//   0 -> worker  a request for slot k (tag kRequestTag + k), answered by a
//                reply with tag kReplyTag + k: ok and the bytes, or the error;
//   0 -> worker  stop, once, when rank 0's command ends (however it ends).
// A worker that cannot load the inputs, or loaded other ones (its signature
// differs), takes no part and rank 0 says so; an evaluation that throws on a
// worker is an error naming the rank, reported as that design's failure.
#pragma once

#include <condition_variable>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

namespace pistonopt::cluster {

// A request's bytes -> the reply's bytes (throws on failure).
using Handler = std::function<std::string(const std::string& request)>;

// The pause between two polls of MPI that found nothing: from 20 us, doubling
// up to 250 us. A message waits at most ~0.25 ms (an evaluation takes
// milliseconds to seconds), and a waiting rank costs a few thousand polls a
// second, not a core (MPI's own blocking calls spin), so the evaluation beside
// it keeps its core.
class PollBackoff {
 public:
  void reset() { pause_us_ = kFirstUs; }
  void pause();

 private:
  static constexpr int kFirstUs = 20;
  static constexpr int kLastUs = 250;
  int pause_us_ = kFirstUs;
};

// Rank 0's side, alive for the whole command (command_line.cc) on rank 0 of a
// job of several ranks; workers() finds it.
class Workers {
 public:
  Workers();
  // Receives the hellos not received yet and stops every worker.
  ~Workers();
  Workers(const Workers&) = delete;
  Workers& operator=(const Workers&) = delete;

  // Receives every worker's hello. Those whose signature is `signature` join
  // with their slots, beside `local_slots` of this rank; returns one remark per
  // rank that does not (and why). Once per command.
  std::vector<std::string> join(const std::string& signature, int local_slots);
  // Slots of the joined ranks, this one's included (after join).
  int slots() const { return total_slots_; }
  int joined_ranks() const { return joined_ranks_; }
  // Evaluations run on each rank so far (by rank).
  std::vector<long> evaluations_by_rank() const;
  // Print them on stderr when the command ends.
  void report_at_end() { report_at_end_ = true; }
  // Runs `request` on a free slot (waiting for one): on this rank through
  // `local`, on a worker through its handler. Thread-safe. Throws what `local`
  // throws, or ClusterError with a worker's error.
  std::string call(const std::string& request, const Handler& local);

 private:
  struct Slot {
    int rank = 0;
    int index = 0;
  };
  void receive_hello(int worker);
  // Waits for the reply of `rank` with `tag`. One waiting thread at a time
  // polls MPI for every reply and hands each to its waiter, so the cost of
  // waiting does not grow with the number of slots.
  std::string await_reply(int rank, int tag);

  std::vector<char> hello_received_;  // by rank
  std::vector<std::string> hello_;    // the hello's bytes, by rank
  bool joined_ = false;
  int total_slots_ = 0;
  int joined_ranks_ = 1;
  mutable std::mutex mutex_;
  std::condition_variable slot_freed_;
  std::vector<Slot> free_;
  std::vector<long> evaluations_;  // by rank
  bool report_at_end_ = false;

  struct Waiter {
    std::condition_variable woken;
  };
  std::mutex mailbox_mutex_;
  bool polling_ = false;                                // a thread is polling MPI
  PollBackoff poll_backoff_;                            // the polling thread's
  std::map<std::pair<int, int>, std::string> arrived_;  // (rank, tag) -> reply
  std::map<std::pair<int, int>, Waiter*> waiting_;      // (rank, tag) -> its waiter
};

// This process's Workers, if it is rank 0 of a job and its command spreads work.
Workers* workers();

// A worker's side: says hello (`slots` evaluations at a time, the signature of
// its inputs) and runs rank 0's requests through `handler` on `slots` threads
// until rank 0 stops it.
void serve(const std::string& signature, int slots, const Handler& handler);
// A worker that cannot take part: tells rank 0 why and waits for its stop.
void refuse(const std::string& reason);

}  // namespace pistonopt::cluster

#include "app/cluster/pool.h"

#include <chrono>
#include <csignal>
#include <cstdio>
#include <deque>
#include <exception>
#include <sstream>
#include <thread>

#include "app/cluster/ranks.h"
#include "app/cluster/wire.h"

namespace pistonopt::cluster {
namespace {

constexpr int kHelloTag = 1;
constexpr int kStopTag = 2;
constexpr int kRequestTag = 1000;  // + slot index (at most 4096 slots per rank)
constexpr int kReplyTag = 20000;   // + slot index; MPI guarantees tags up to 32767
constexpr int kMaxSlots = 4096;
constexpr std::uint8_t kReplyOk = 0;
constexpr std::uint8_t kReplyError = 1;

Workers* g_workers = nullptr;

std::string hello_bytes(int slots, const std::string& signature, const std::string& refusal) {
  WireWriter w;
  w.put(static_cast<std::int32_t>(slots));
  w.put_text(signature);
  w.put_text(refusal);
  return w.take();
}

// The first line where two signatures differ, for the remark.
std::string first_difference(const std::string& ours, const std::string& theirs) {
  std::istringstream a(ours), b(theirs);
  std::string line_a, line_b;
  while (true) {
    const bool more_a = static_cast<bool>(std::getline(a, line_a));
    const bool more_b = static_cast<bool>(std::getline(b, line_b));
    if (!more_a && !more_b) return "";
    if (!more_a) line_a = "(nothing)";
    if (!more_b) line_b = "(nothing)";
    if (line_a != line_b) return "rank 0 has \"" + line_a + "\", it has \"" + line_b + "\"";
  }
}

std::string reply_bytes(std::uint8_t status, const std::string& body) {
  std::string bytes(1, static_cast<char>(status));
  bytes += body;
  return bytes;
}

}  // namespace

void PollBackoff::pause() {
  std::this_thread::sleep_for(std::chrono::microseconds(pause_us_));
  pause_us_ = std::min(2 * pause_us_, kLastUs);
}

Workers::Workers()
    : hello_received_(static_cast<std::size_t>(ranks()), 0),
      hello_(static_cast<std::size_t>(ranks())),
      evaluations_(static_cast<std::size_t>(ranks()), 0) {
  g_workers = this;
}

Workers::~Workers() {
  g_workers = nullptr;
  if (report_at_end_) {
    std::string text = "MPI: evaluations by rank:";
    const std::vector<long> counts = evaluations_by_rank();
    for (std::size_t r = 0; r < counts.size(); ++r) {
      text += (r == 0 ? " " : ", ") + std::to_string(counts[r]);
    }
    std::fprintf(stderr, "%s\n", text.c_str());
  }
  try {
    for (int worker = 1; worker < ranks(); ++worker) {
      receive_hello(worker);  // every worker says hello once, whatever happened here
      send(worker, kStopTag, "");
    }
  } catch (const std::exception&) {
    abort_all(1);  // a worker that cannot be stopped would hang the job
  }
}

Workers* workers() { return g_workers; }

std::vector<long> Workers::evaluations_by_rank() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return evaluations_;
}

void Workers::receive_hello(int worker) {
  const auto k = static_cast<std::size_t>(worker);
  if (hello_received_[k]) return;
  hello_[k] = wait_for(worker, kHelloTag).bytes;
  hello_received_[k] = 1;
}

std::vector<std::string> Workers::join(const std::string& signature, int local_slots) {
  std::vector<std::string> remarks;
  if (joined_) return remarks;
  joined_ = true;
  for (int s = 0; s < local_slots; ++s) free_.push_back({0, s});
  total_slots_ = local_slots;
  for (int worker = 1; worker < ranks(); ++worker) {
    receive_hello(worker);
    WireReader r(hello_[static_cast<std::size_t>(worker)]);
    const auto slots = r.get<std::int32_t>();
    const std::string theirs = r.get_text();
    const std::string refusal = r.get_text();
    const std::string name = "MPI rank " + std::to_string(worker);
    if (!refusal.empty()) {
      remarks.push_back(name + " takes no part: " + refusal);
    } else if (theirs != signature) {
      remarks.push_back(name + " takes no part: it read other inputs (" +
                        first_difference(signature, theirs) +
                        "); are the files the same on every node?");
    } else {
      for (int s = 0; s < slots; ++s) free_.push_back({worker, s});
      total_slots_ += slots;
      ++joined_ranks_;
    }
  }
  return remarks;
}

std::string Workers::call(const std::string& request, const Handler& local) {
  Slot slot;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    slot_freed_.wait(lock, [this] { return !free_.empty(); });
    slot = free_.back();
    free_.pop_back();
    ++evaluations_[static_cast<std::size_t>(slot.rank)];
  }
  struct Release {
    Workers* self;
    Slot slot;
    ~Release() {
      {
        const std::lock_guard<std::mutex> lock(self->mutex_);
        self->free_.push_back(slot);
      }
      self->slot_freed_.notify_one();
    }
  } release{this, slot};

  if (slot.rank == 0) return local(request);
  send(slot.rank, kRequestTag + slot.index, request);
  const std::string reply = await_reply(slot.rank, kReplyTag + slot.index);
  if (reply.empty()) throw ClusterError("MPI rank " + std::to_string(slot.rank) + ": empty reply");
  if (static_cast<std::uint8_t>(reply[0]) != kReplyOk) {
    throw ClusterError("MPI rank " + std::to_string(slot.rank) + ": " + reply.substr(1));
  }
  return reply.substr(1);
}

std::string Workers::await_reply(int rank, int tag) {
  const std::pair<int, int> key{rank, tag};
  Waiter me;
  std::unique_lock<std::mutex> lock(mailbox_mutex_);
  waiting_[key] = &me;
  for (;;) {
    if (const auto it = arrived_.find(key); it != arrived_.end()) {
      std::string reply = std::move(it->second);
      arrived_.erase(it);
      waiting_.erase(key);
      // Someone must poll for the others once this thread leaves.
      if (!polling_ && !waiting_.empty()) waiting_.begin()->second->woken.notify_one();
      return reply;
    }
    if (polling_) {
      me.woken.wait(lock);
      continue;
    }
    polling_ = true;
    lock.unlock();
    std::vector<Message> replies;
    while (std::optional<Message> m = take(-1, -1)) replies.push_back(std::move(*m));
    if (replies.empty()) {
      poll_backoff_.pause();  // only the polling thread touches it
    } else {
      poll_backoff_.reset();
    }
    lock.lock();
    polling_ = false;
    for (Message& m : replies) {
      const std::pair<int, int> from{m.source, m.tag};
      arrived_[from] = std::move(m.bytes);
      if (const auto it = waiting_.find(from); it != waiting_.end()) it->second->woken.notify_one();
    }
  }
}

void serve(const std::string& signature, int slots, const Handler& handler) {
  slots = std::max(1, std::min(slots, kMaxSlots));
  // Ctrl-C or a batch system's SIGTERM reaches every rank: rank 0 stops its
  // run after the designs under way, which this rank finishes, and then stops
  // this rank; the launcher's SIGKILL still ends it if rank 0 is gone.
  std::signal(SIGINT, SIG_IGN);
  std::signal(SIGTERM, SIG_IGN);
  send(0, kHelloTag, hello_bytes(slots, signature, ""));
  // This thread receives; `slots` threads evaluate, each reply sent by its thread.
  std::mutex mutex;
  std::condition_variable arrived;
  std::condition_variable freed;
  std::deque<Message> queue;
  int busy = 0;  // requests queued or being evaluated (rank 0 sends at most `slots`)
  bool stopping = false;
  const auto evaluate = [&] {
    for (;;) {
      Message m;
      {
        std::unique_lock<std::mutex> lock(mutex);
        arrived.wait(lock, [&] { return stopping || !queue.empty(); });
        if (queue.empty()) return;  // stopping, nothing left
        m = std::move(queue.front());
        queue.pop_front();
      }
      std::string reply;
      try {
        reply = reply_bytes(kReplyOk, handler(m.bytes));
      } catch (const std::exception& e) {
        reply = reply_bytes(kReplyError, e.what());
      } catch (...) {
        reply = reply_bytes(kReplyError, "unknown exception");
      }
      send(0, kReplyTag + (m.tag - kRequestTag), reply);
      {
        const std::lock_guard<std::mutex> lock(mutex);
        --busy;
      }
      freed.notify_one();
    }
  };
  std::vector<std::thread> threads;
  for (int t = 0; t < slots; ++t) threads.emplace_back(evaluate);
  PollBackoff backoff;
  for (;;) {
    {
      // No polling while every slot is taken: nothing can come but a request
      // for a free slot (or stop, when all are free).
      std::unique_lock<std::mutex> lock(mutex);
      freed.wait(lock, [&] { return busy < slots; });
    }
    std::optional<Message> m = take(0, -1);
    if (!m) {
      backoff.pause();
      continue;
    }
    backoff.reset();
    const bool stop = m->tag == kStopTag;
    {
      const std::lock_guard<std::mutex> lock(mutex);
      if (stop) {
        stopping = true;
      } else {
        queue.push_back(std::move(*m));
        ++busy;
      }
    }
    if (stop) {
      arrived.notify_all();
      break;
    }
    arrived.notify_one();
  }
  for (auto& thread : threads) thread.join();
}

void refuse(const std::string& reason) {
  send(0, kHelloTag, hello_bytes(0, "", reason.empty() ? "it could not start" : reason));
  (void)wait_for(0, kStopTag);
}

}  // namespace pistonopt::cluster

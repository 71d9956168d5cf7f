#include "optim/study_runner.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <mutex>
#include <thread>

namespace pistonopt {
namespace {

CaseStatus case_status(SimulationStatus status) {
  switch (status) {
    case SimulationStatus::converged:
      return CaseStatus::converged;
    case SimulationStatus::not_converged:
      return CaseStatus::not_converged;
    case SimulationStatus::numerical_failure:
      return CaseStatus::numerical_failure;
    case SimulationStatus::not_run:
      break;
  }
  return CaseStatus::failed;
}

}  // namespace

const char* to_string(CaseStatus status) {
  switch (status) {
    case CaseStatus::not_run:
      return "not_run";
    case CaseStatus::converged:
      return "converged";
    case CaseStatus::not_converged:
      return "not_converged";
    case CaseStatus::numerical_failure:
      return "numerical_failure";
    case CaseStatus::invalid_config:
      return "invalid_config";
    case CaseStatus::failed:
      return "failed";
  }
  return "?";
}

bool StudyCaseResult::simulated() const {
  return status == CaseStatus::converged || status == CaseStatus::not_converged ||
         status == CaseStatus::numerical_failure;
}

bool StudyResult::all_converged() const {
  for (const auto& c : cases) {
    if (!c.converged()) return false;
  }
  return true;
}

StudyResult run_cases(const std::vector<StudyCaseInput>& cases, int jobs,
                      const CaseProgressCallback& progress, const CaseSimulator& simulator) {
  const auto start = std::chrono::steady_clock::now();
  const std::size_t total = cases.size();
  StudyResult result;
  result.cases.resize(total);

  std::mutex mutex;
  std::size_t finished = 0;
  std::exception_ptr callback_error;
  std::atomic<bool> stop{false};
  const auto report = [&](std::size_t i) {
    const std::lock_guard<std::mutex> lock(mutex);
    ++finished;
    if (!progress || callback_error) return;
    try {
      progress(CaseProgress{i, finished, total, &result.cases[i]});
    } catch (...) {
      callback_error = std::current_exception();
      stop = true;
    }
  };

  // Every config first: the invalid ones are reported before anything runs.
  std::vector<std::size_t> queue;
  for (std::size_t i = 0; i < total; ++i) {
    StudyCaseResult& r = result.cases[i];
    if (cases[i].options) {
      r.options = *cases[i].options;
      queue.push_back(i);
    } else {
      r.status = CaseStatus::invalid_config;
      r.message = cases[i].invalid_reason;
      report(i);
    }
  }

  std::atomic<std::size_t> next{0};
  const auto work = [&]() {
    while (!stop) {
      const std::size_t k = next++;
      if (k >= queue.size()) return;
      const std::size_t i = queue[k];
      StudyCaseResult& r = result.cases[i];
      try {
        r.simulation = simulator ? simulator(i, r.options) : simulate(r.options);
        r.status = case_status(r.simulation.summary.status);
        r.message = r.simulation.summary.message;
        if (r.status == CaseStatus::failed && r.message.empty()) {
          r.message = "the simulation did not run";
        }
      } catch (const std::exception& e) {
        r.status = CaseStatus::failed;
        r.message = e.what();
      } catch (...) {
        r.status = CaseStatus::failed;
        r.message = "unknown exception";
      }
      report(i);
    }
  };

  int workers = jobs > 0 ? jobs : static_cast<int>(std::thread::hardware_concurrency());
  workers =
      std::max(1, std::min(workers, static_cast<int>(std::max<std::size_t>(queue.size(), 1))));
  result.jobs = workers;
  std::vector<std::thread> threads;
  try {
    for (int t = 0; t < workers; ++t) threads.emplace_back(work);
  } catch (...) {
    stop = true;
    for (auto& thread : threads) thread.join();
    throw;
  }
  for (auto& thread : threads) thread.join();
  if (callback_error) std::rethrow_exception(callback_error);

  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace pistonopt

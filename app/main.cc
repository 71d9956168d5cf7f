// pistonopt: command-line front end.
//
//   pistonopt keys [--markdown]
//   pistonopt simulate CONFIG [--set KEY=VALUE]... [--out DIR] [--plot] [--json]
//   pistonopt study STUDY [--set KEY=VALUE]... [--out DIR] [--plot] [--json] [--jobs N]
//   pistonopt optimise CONFIG [--set KEY=VALUE]... [--out DIR] [--resume] [--jobs N] [--json]
//                             [--plot]
//   pistonopt pareto CONFIG [--set KEY=VALUE]... [--out DIR] [--method epsilon|nsga2]
//                           [--jobs N] [--resume] [--plot] [--json]
//
// Exit codes: 0 converged (every case of a study; optimise: a feasible optimum was
// found); 1 unexpected error; 2 bad command line, configuration, study or
// optimisation file (nothing written); 3 the run (or a case of the study) did not
// reach the periodic steady state (results are still printed and written);
// optimise: no feasible design was found (the report is still written); pareto:
// the front is empty.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <system_error>
#include <vector>

#include "model/piston_simulation.h"
#include "app/config.h"
#include "optim/design_problem.h"
#include "app/history.h"
#include "app/commands/keys.h"
#include "app/commands/optimise.h"
#include "app/optimise_config.h"
#include "app/report/optimise_report.h"
#include "app/output.h"
#include "app/report/pareto_report.h"
#include "app/commands/pareto_run.h"
#include "optim/piston_evaluator.h"
#include "app/study.h"
#include "app/report/study_output.h"

namespace {

namespace fs = std::filesystem;

constexpr int kExitOk = 0;
constexpr int kExitError = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitNotConverged = 3;

struct SimulateArgs {
  std::string config;
  std::vector<std::string> sets;
  std::string out;
  bool plot = false;
  bool json = false;
  std::vector<double> pressure_at_deg;
};

// Checks --out and the options that need it; prints the error and returns false.
bool check_out_dir(const std::string& out, bool plot) {
  if (plot && out.empty()) {
    std::cerr << "error: --plot needs --out DIR (the PNGs are written there)\n";
    return false;
  }
  if (!out.empty()) {
    std::error_code ec;
    if (fs::exists(out, ec) && !fs::is_directory(out, ec)) {
      std::cerr << "error: --out " << out << " exists and is not a directory\n";
      return false;
    }
    // The directory (or the nearest existing one above it, where it will be
    // created) must be a writable directory, checked before anything runs.
    fs::path existing = fs::absolute(fs::path(out), ec);
    while (!existing.empty() && !fs::exists(existing, ec) && existing.has_relative_path()) {
      existing = existing.parent_path();
    }
    if (!fs::is_directory(existing, ec)) {
      std::cerr << "error: --out " << out << " cannot be created: " << existing.string()
                << " is not a directory (must be a writable directory or a path that can be "
                   "created)\n";
      return false;
    }
    if (::access(existing.c_str(), W_OK | X_OK) != 0) {
      std::cerr << "error: --out " << out << " cannot be written: " << existing.string()
                << " is not writable (must be a writable directory or a path that can be "
                   "created)\n";
      return false;
    }
  }
  return true;
}

int run_simulate(const SimulateArgs& args) {
  if (!check_out_dir(args.out, args.plot)) return kExitBadInput;
  if (!args.pressure_at_deg.empty() && args.out.empty()) {
    std::cerr << "error: --pressure-at needs --out DIR (the fields are written there)\n";
    return kExitBadInput;
  }

  pistonopt::PistonModelOptions options;
  try {
    options = pistonopt::load_config(args.config, args.sets);
  } catch (const pistonopt::ConfigError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitBadInput;
  }

  pistonopt::SimulationRequest request;
  request.snapshot_crank_deg = args.pressure_at_deg;
  if (!args.json) {
    request.progress = [](const pistonopt::SimulationProgress& p) {
      std::fprintf(stderr, "cycle %3d  %-8s  periodic residual %.3e\n", p.cycle, p.phase.c_str(),
                   p.periodic_residual);
    };
  }
  const pistonopt::SimulationResult result = pistonopt::simulate(options, request);
  const pistonopt::SimulationSummary& summary = result.summary;

  if (args.json) {
    std::cout << pistonopt::summary_json(summary) << std::flush;
  } else {
    std::cout << pistonopt::summary_text(summary) << std::flush;
  }

  if (!args.out.empty()) {
    const fs::path dir(args.out);
    for (const auto& file : pistonopt::write_results(dir, result)) {
      if (!args.json) std::cerr << "wrote " << file.string() << "\n";
    }
    for (const auto& snap : result.snapshots) {
      const fs::path file = pistonopt::write_pressure_field(dir, snap);
      if (!args.json) std::cerr << "wrote " << file.string() << "\n";
    }
    if (args.plot) {
      const std::string title = fs::path(args.config).stem().string();
      const pistonopt::PlotReport plots = pistonopt::write_plots(dir, result, options, title);
      if (!plots.ok) std::cerr << "warning: " << plots.message << "\n";
      for (const auto& file : plots.files) {
        if (!args.json) std::cerr << "wrote " << file.string() << "\n";
      }
    }
  }

  if (!summary.converged()) {
    std::cerr << "pistonopt: the run did not reach the periodic steady state ("
              << pistonopt::to_string(summary.status)
              << (summary.message.empty() ? "" : ": " + summary.message) << ")\n";
    return kExitNotConverged;
  }
  return kExitOk;
}

struct StudyArgs {
  std::string study;
  std::vector<std::string> sets;
  std::string out;
  bool plot = false;
  bool json = false;
  int jobs = 0;
};

int run_study(const StudyArgs& args) {
  if (!check_out_dir(args.out, args.plot)) return kExitBadInput;

  pistonopt::Study study;
  try {
    study = pistonopt::load_study(args.study, args.sets);
  } catch (const pistonopt::StudyError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitBadInput;
  }

  pistonopt::StudyProgressCallback progress;
  if (!args.json) {
    std::cerr << "study " << args.study << ": " << study.cases.size() << " cases in "
              << study.groups.size() << " groups\n";
    progress = [](const pistonopt::StudyProgress& p) {
      const pistonopt::StudyCaseResult& r = *p.result;
      std::string line = "[" + std::to_string(p.finished) + "/" + std::to_string(p.total) + "] " +
                         p.study_case->name + "  " + pistonopt::to_string(r.status);
      if (r.simulated()) {
        char time[32];
        std::snprintf(time, sizeof time, "  (%d cycles, %.1f s)", r.simulation.summary.cycles,
                      r.simulation.summary.wall_time_s);
        line += time;
      }
      if (!r.converged() && !r.message.empty()) line += ": " + r.message;
      std::cerr << line << "\n" << std::flush;
    };
  }
  const pistonopt::StudyResult result = pistonopt::run_study(study, args.jobs, progress);
  if (!args.json) {
    std::fprintf(stderr, "%zu cases on %d threads in %.1f s\n", study.cases.size(), result.jobs,
                 result.wall_time_s);
  }

  if (args.json) {
    std::cout << pistonopt::study_json(study, result) << std::flush;
  } else {
    std::cout << pistonopt::study_table_text(study, result) << std::flush;
  }

  if (!args.out.empty()) {
    const fs::path dir(args.out);
    pistonopt::write_study_results(dir, study, result);
    if (!args.json) {
      std::cerr << "wrote " << (dir / "study.csv").string() << ", study.md, study.json and "
                << study.cases.size() << " case directories <case>/{summary.json,cycle.csv}\n";
    }
    if (args.plot) {
      const pistonopt::PlotReport plots = pistonopt::write_study_plots(dir, study, result);
      if (!plots.ok) std::cerr << "warning: " << plots.message << "\n";
      for (const auto& file : plots.files) {
        if (!args.json) std::cerr << "wrote " << file.string() << "\n";
      }
    }
  }

  std::size_t failed = 0;
  for (const auto& r : result.cases) failed += r.converged() ? 0 : 1;
  if (failed > 0) {
    std::cerr << "pistonopt: " << failed << " of " << study.cases.size()
              << " cases did not converge:";
    for (std::size_t i = 0; i < study.cases.size(); ++i) {
      if (!result.cases[i].converged()) {
        std::cerr << " " << study.cases[i].name << " ("
                  << pistonopt::to_string(result.cases[i].status) << ")";
      }
    }
    std::cerr << "\n";
    return kExitNotConverged;
  }
  return kExitOk;
}

struct OptimiseArgs {
  std::string config;
  std::vector<std::string> sets;
  std::string out;
  bool resume = false;
  int jobs = 0;  // 0: the file's driver.jobs
  bool json = false;
  bool plot = false;
};

// Set by the first Ctrl-C: the driver stops at its next evaluation and the
// results so far are reported; a second Ctrl-C kills as usual.
std::atomic<bool> g_interrupted{false};

extern "C" void on_interrupt(int /*signal*/) {
  g_interrupted = true;
  std::signal(SIGINT, SIG_DFL);
}

std::string seconds_text(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  char buffer[32];
  if (seconds < 120) {
    std::snprintf(buffer, sizeof buffer, "%.0f s", seconds);
  } else {
    std::snprintf(buffer, sizeof buffer, "%d min %02d s", static_cast<int>(seconds) / 60,
                  static_cast<int>(seconds) % 60);
  }
  return buffer;
}

// The progress of an optimisation on stderr: one line rewritten in place on a
// terminal, plain lines every few seconds otherwise. Called by the problem's
// observer (one evaluation at a time, in order).
class OptimiseProgress {
 public:
  OptimiseProgress(const pistonopt::OptimiseConfig& config, bool quiet)
      : config_(config),
        names_(pistonopt::constraint_names(config)),
        budget_(static_cast<long>(config.driver.max_evaluations) * config.driver.starts),
        quiet_(quiet),
        terminal_(::isatty(::fileno(stderr)) == 1),
        start_(Clock::now()),
        last_line_(start_) {}

  void update(const pistonopt::Evaluation& e) {
    ++simulated_;
    known_ = e.index;  // preloaded evaluations included
    if (e.feasible) ++feasible_;
    if (e.feasible && (!best_ || e.objective < best_->objective)) best_ = e;
    last_ = e;
    if (quiet_) return;
    const auto now = Clock::now();
    if (terminal_) {
      std::fprintf(stderr, "\r%s\033[K", line(now).c_str());
      std::fflush(stderr);
    } else if (simulated_ == 1 || now - last_line_ >= std::chrono::seconds(5)) {
      std::fprintf(stderr, "%s\n", line(now).c_str());
      last_line_ = now;
    }
  }

  // The last state, on its own line.
  void finish() {
    if (quiet_ || simulated_ == 0) return;
    if (terminal_) {
      std::fprintf(stderr, "\r%s\033[K\n", line(Clock::now()).c_str());
    } else {
      std::fprintf(stderr, "%s\n", line(Clock::now()).c_str());
    }
  }

 private:
  using Clock = std::chrono::steady_clock;

  std::string line(Clock::time_point now) const {
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const long left = std::max(0L, budget_ - static_cast<long>(known_));
    const double remaining = elapsed / std::max(1, simulated_) * static_cast<double>(left);
    char head[64];
    std::snprintf(head, sizeof head, "[%3d/%ld] ", known_, budget_);
    std::string out = head;
    const std::string unit = pistonopt::unit_of(config_.objective);
    if (best_) {
      char best[96];
      std::snprintf(best, sizeof best, "best %.6g%s%s (#%d)", best_->objective,
                    unit.empty() ? "" : " ", unit.c_str(), best_->index);
      out += best;
    } else {
      out += "no feasible design yet";
    }
    out += " | feasible " + std::to_string(feasible_) + "/" + std::to_string(simulated_);
    if (last_) out += " | #" + std::to_string(last_->index) + " " + constraint_status(*last_);
    out += " | " + seconds_text(elapsed) + ", ~" + seconds_text(remaining) + " left at most";
    return out;
  }

  // Feasible, or the worst violated constraint, or why the design failed.
  std::string constraint_status(const pistonopt::Evaluation& e) const {
    if (!e.result.ok) return pistonopt::to_string(e.result.status);
    if (e.feasible) return "feasible";
    std::size_t worst = 0;
    for (std::size_t i = 1; i < e.constraints.size(); ++i) {
      if (e.constraints[i] > e.constraints[worst]) worst = i;
    }
    return worst < names_.size() ? "violates " + names_[worst] : "infeasible";
  }

  const pistonopt::OptimiseConfig& config_;
  std::vector<std::string> names_;
  long budget_;
  int known_ = 0;
  bool quiet_;
  bool terminal_;
  Clock::time_point start_;
  Clock::time_point last_line_;
  int simulated_ = 0;
  int feasible_ = 0;
  std::optional<pistonopt::Evaluation> best_;
  std::optional<pistonopt::Evaluation> last_;
};

// --resume: the history must exist and belong to the file's design variables.
// Checked before anything runs so that a history that does not fit is bad
// input (exit 2, nothing written); the run reads it again. Prints the error.
bool resumable(const fs::path& history, const pistonopt::OptimiseConfig& config) {
  std::error_code ec;
  if (!fs::is_regular_file(history, ec)) {
    std::cerr << "error: --resume: no " << history.string()
              << " to continue (run without --resume first)\n";
    return false;
  }
  std::vector<std::string> keys;
  for (const auto& v : config.variables) keys.push_back(v.key);
  try {
    (void)pistonopt::read_history(history, keys);
  } catch (const pistonopt::HistoryError& e) {
    std::cerr << "error: --resume: " << e.what() << "\n";
    return false;
  }
  return true;
}

// Checks --out, --plot and --resume (which continues DIR/history_name) and
// loads the optimisation file; prints the error and returns nullopt when bad.
std::optional<pistonopt::OptimiseConfig> load_run_file(const std::string& path,
                                                       const std::vector<std::string>& sets,
                                                       const std::string& out, bool plot,
                                                       bool resume, const char* history_name) {
  if (!check_out_dir(out, plot)) return std::nullopt;
  if (resume && out.empty()) {
    std::cerr << "error: --resume needs --out DIR (it continues DIR/" << history_name << ")\n";
    return std::nullopt;
  }
  try {
    return pistonopt::load_optimise_config(path, sets);
  } catch (const pistonopt::OptimiseConfigError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return std::nullopt;
  }
}

int run_optimise(const OptimiseArgs& args) {
  std::optional<pistonopt::OptimiseConfig> loaded =
      load_run_file(args.config, args.sets, args.out, args.plot, args.resume, "history.csv");
  if (!loaded) return kExitBadInput;
  pistonopt::OptimiseConfig& config = *loaded;
  if (args.jobs > 0) config.driver.jobs = args.jobs;

  const fs::path dir(args.out);
  pistonopt::OptimiseRunOptions run;
  if (!args.out.empty()) run.history = dir / "history.csv";
  run.resume = args.resume;
  if (args.resume && !resumable(run.history, config)) return kExitBadInput;

  if (!args.json) {
    std::cerr << "optimise " << args.config << ": " << config.variables.size()
              << " variables, minimise " << config.objective << ", "
              << config.constraints.size() + config.lands.size() << " constraints, "
              << pistonopt::to_string(config.driver.algorithm) << " ("
              << config.driver.max_evaluations << " evaluations";
    if (config.driver.starts > 1) std::cerr << " x " << config.driver.starts << " starts";
    std::cerr << ")\n";
  }
  OptimiseProgress progress(config, args.json);
  run.progress = [&progress](const pistonopt::Evaluation& e) { progress.update(e); };
  run.note = [&args](const std::string& text) {
    if (!args.json) std::cerr << "note: " << text << "\n";
  };
  run.stop = [] { return g_interrupted.load(); };

  g_interrupted = false;
  std::signal(SIGINT, on_interrupt);
  pistonopt::OptimiseOutcome outcome;
  try {
    outcome = pistonopt::run_optimise(config, run);
  } catch (...) {
    std::signal(SIGINT, SIG_DFL);
    throw;
  }
  std::signal(SIGINT, SIG_DFL);
  progress.finish();
  const pistonopt::OptimiserResult& result = outcome.result;

  if (args.json) {
    std::cout << pistonopt::optimise_json(config, outcome) << std::flush;
  } else {
    std::cout << pistonopt::comparison_table_text(config, outcome) << "\n"
              << "driver " << result.driver << ": " << pistonopt::to_string(result.status)
              << (result.message.empty() ? "" : " (" + result.message + ")") << "\n";
    if (result.best) {
      const auto limits = pistonopt::active_limits(config, *result.best);
      std::cout << "limiting the optimum: ";
      if (limits.empty()) std::cout << "nothing (an interior optimum)";
      for (std::size_t i = 0; i < limits.size(); ++i) {
        std::cout << (i == 0 ? "" : "; ") << limits[i];
      }
      std::cout << "\n";
    }
    std::cout << outcome.simulations << " simulations (" << outcome.evaluations.size()
              << " designs";
    if (outcome.preloaded > 0) std::cout << ", " << outcome.preloaded << " from history.csv";
    char time[32];
    std::snprintf(time, sizeof time, "%.1f", outcome.wall_time_s);
    std::cout << ") in " << time << " s\n" << std::flush;
  }

  if (!args.out.empty()) {
    for (const auto& file : pistonopt::write_optimise_results(dir, config, outcome)) {
      if (!args.json) std::cerr << "wrote " << file.string() << "\n";
    }
    if (!args.json) std::cerr << "wrote " << run.history.string() << "\n";
    if (args.plot) {
      pistonopt::PistonEvaluator evaluator(config.base_model, config.variables);
      // As in the run: the optimum from the baseline's orbit, so its films are
      // those of the evaluation reported.
      if (config.warm_start) evaluator.set_warm_start_anchor(outcome.baseline.x);
      const pistonopt::DesignRun base_run = evaluator.run(outcome.baseline.x);
      std::optional<pistonopt::DesignRun> best_run;
      if (result.best) best_run = evaluator.run(result.best->x);
      const pistonopt::PlotReport plots = pistonopt::write_optimise_plots(
          dir, config, outcome, &base_run, best_run ? &*best_run : nullptr);
      if (!plots.ok) std::cerr << "warning: " << plots.message << "\n";
      for (const auto& file : plots.files) {
        if (!args.json) std::cerr << "wrote " << file.string() << "\n";
      }
    }
  }

  if (!result.best) {
    std::cerr << "pistonopt: no feasible design was found ("
              << pistonopt::to_string(result.status)
              << (result.message.empty() ? "" : ": " + result.message) << ")\n";
    return kExitNotConverged;
  }
  return kExitOk;
}

struct ParetoArgs {
  std::string config;
  std::vector<std::string> sets;
  std::string out;
  std::string method;  // empty: [pareto] method
  int jobs = 0;        // 0: [pareto] jobs
  bool resume = false;
  bool plot = false;
  bool json = false;
};

int run_pareto(const ParetoArgs& args) {
  std::optional<pistonopt::OptimiseConfig> loaded =
      load_run_file(args.config, args.sets, args.out, args.plot, args.resume, "evaluations.csv");
  if (!loaded) return kExitBadInput;
  pistonopt::OptimiseConfig& config = *loaded;
  if (!config.has_pareto) {
    std::cerr << "error: " << args.config
              << ": no [pareto] table (it names the second figure of the front; see "
                 "configs/pareto.toml)\n";
    return kExitBadInput;
  }
  if (!args.method.empty()) config.pareto.method = *pistonopt::parse_pareto_method(args.method);
  if (args.jobs > 0) config.pareto.jobs = args.jobs;

  const fs::path dir(args.out);
  pistonopt::OptimiseRunOptions run;
  if (!args.out.empty()) run.history = dir / "evaluations.csv";
  run.resume = args.resume;
  if (args.resume && !resumable(run.history, config)) return kExitBadInput;

  const auto start = std::chrono::steady_clock::now();
  std::atomic<int> simulations{0};
  if (!args.json) {
    const pistonopt::ParetoOptions& p = config.pareto;
    std::cerr << "pareto " << args.config << ": " << config.variables.size() << " variables, "
              << config.objective << " (min) against " << p.figure << " ("
              << (p.maximise ? "max" : "min") << "), " << pistonopt::to_string(p.method);
    if (p.method == pistonopt::ParetoMethod::epsilon) {
      std::cerr << " (" << p.points << " levels, " << pistonopt::to_string(config.driver.algorithm)
                << ")";
    } else {
      std::cerr << " (" << p.population << " x " << p.generations << " generations, seed " << p.seed
                << ")";
    }
    std::cerr << ", " << p.jobs << " job" << (p.jobs > 1 ? "s" : "") << "\n";
  }
  run.progress = [&simulations](const pistonopt::Evaluation&) { ++simulations; };
  run.note = [&args](const std::string& text) {
    if (!args.json) std::cerr << "note: " << text << "\n";
  };
  run.stop = [] { return g_interrupted.load(); };
  const auto lines = [&](const std::string& text) {
    if (args.json) return;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::fprintf(stderr, "[%s, %d simulations] %s\n", seconds_text(elapsed).c_str(),
                 simulations.load(), text.c_str());
  };

  g_interrupted = false;
  std::signal(SIGINT, on_interrupt);
  pistonopt::ParetoOutcome outcome;
  try {
    outcome = pistonopt::run_pareto(config, run, lines);
  } catch (...) {
    std::signal(SIGINT, SIG_DFL);
    throw;
  }
  std::signal(SIGINT, SIG_DFL);

  if (args.json) {
    std::cout << pistonopt::pareto_json(config, outcome) << std::flush;
  } else {
    std::cout << pistonopt::pareto_table_text(config, outcome) << "\n"
              << pistonopt::pareto_summary_text(config, outcome) << std::flush;
  }
  if (!args.out.empty()) {
    for (const auto& file : pistonopt::write_pareto_results(dir, config, outcome)) {
      if (!args.json) std::cerr << "wrote " << file.string() << "\n";
    }
    if (!args.json) std::cerr << "wrote " << run.history.string() << "\n";
    if (args.plot) {
      const pistonopt::PlotReport plot = pistonopt::write_pareto_plot(dir, config, outcome);
      if (!plot.ok) std::cerr << "warning: " << plot.message << "\n";
      for (const auto& file : plot.files) {
        if (!args.json) std::cerr << "wrote " << file.string() << "\n";
      }
    }
  }
  if (outcome.front.front.empty()) {
    std::cerr << "pistonopt: the front is empty (no feasible design was found"
              << (outcome.front.note.empty() ? "" : ": " + outcome.front.note) << ")\n";
    return kExitNotConverged;
  }
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"pistonopt: piston lubrication simulator of a hermetic compressor"};
  app.require_subcommand(1);
  // Command-line errors read like every other bad input: "error: ...".
  app.failure_message([](const CLI::App* command, const CLI::Error& e) {
    return "error: " + CLI::FailureMessage::simple(command, e);
  });

  bool keys_markdown = false;
  CLI::App* keys = app.add_subcommand(
      "keys", "list the config keys: type, allowed values, default (the key registry)");
  keys->add_flag("--markdown", keys_markdown,
                 "print them as Markdown tables (docs/configuration.md is this output)");

  SimulateArgs args;
  CLI::App* simulate =
      app.add_subcommand("simulate", "simulate one converged piston cycle from a config");
  simulate->add_option("config", args.config, "TOML configuration file")->required();
  simulate
      ->add_option("--set", args.sets,
                   "override a config key, e.g. --set piston.clearance_um=4 (repeatable)")
      ->allow_extra_args(false)
      ->type_name("KEY=VALUE");
  simulate->add_option("--out", args.out,
                       "write summary.json and cycle.csv (and the plots) into DIR");
  simulate->add_flag("--plot", args.plot, "draw PNG plots with gnuplot into the --out DIR");
  simulate->add_flag("--json", args.json, "print the summary as one JSON object on stdout");
  simulate
      ->add_option("--pressure-at", args.pressure_at_deg,
                   "write the film pressure field at this crank angle [deg] into the --out DIR "
                   "as pressure_<deg>deg.csv (repeatable; the nearest crank step is used)")
      ->check(CLI::Range(-3600.0, 3600.0))
      ->allow_extra_args(false)
      ->type_name("DEG");

  StudyArgs study_args;
  CLI::App* study = app.add_subcommand(
      "study", "run the cases of a parametric study file in parallel and tabulate them");
  study->add_option("config", study_args.study, "TOML study file (see configs/study.toml)")
      ->required();
  study
      ->add_option("--set", study_args.sets,
                   "override a config key in every case, after the study's own set and before "
                   "the case's (repeatable)")
      ->allow_extra_args(false)
      ->type_name("KEY=VALUE");
  study->add_option(
      "--out", study_args.out,
      "write study.csv, study.md, study.json and <case>/{summary.json,cycle.csv} into DIR");
  study
      ->add_option("--jobs", study_args.jobs,
                   "cases run at the same time (default: the number of hardware threads)")
      ->check(CLI::Range(1, 4096))
      ->type_name("N");
  study->add_flag("--plot", study_args.plot,
                  "draw per-group overlay PNGs with gnuplot into the --out DIR");
  study->add_flag("--json", study_args.json,
                  "print {\"cases\": [...]} as JSON on stdout (and no progress on stderr)");

  OptimiseArgs optimise_args;
  CLI::App* optimise = app.add_subcommand(
      "optimise", "search the design variables of an optimisation file for the least objective");
  optimise
      ->add_option("config", optimise_args.config,
                   "TOML optimisation file (see configs/optimise.toml)")
      ->required();
  optimise
      ->add_option("--set", optimise_args.sets,
                   "override a config key in every evaluation, after the file's own set "
                   "(repeatable)")
      ->allow_extra_args(false)
      ->type_name("KEY=VALUE");
  optimise->add_option("--out", optimise_args.out,
                       "write history.csv (as it goes), report.md, optimise.json and best.toml "
                       "into DIR");
  optimise->add_flag("--resume", optimise_args.resume,
                     "continue from DIR/history.csv (needs --out): its designs are not "
                     "simulated again");
  optimise
      ->add_option("--jobs", optimise_args.jobs,
                   "starts of a multi-start run at the same time (default: driver.jobs)")
      ->check(CLI::Range(1, 4096))
      ->type_name("N");
  optimise->add_flag("--json", optimise_args.json,
                     "print the result as one JSON object on stdout (and no progress on stderr)");
  optimise->add_flag("--plot", optimise_args.plot,
                     "draw the convergence history and the films of the optimum against the "
                     "baseline with gnuplot into the --out DIR");

  ParetoArgs pareto_args;
  CLI::App* pareto = app.add_subcommand(
      "pareto", "trace the Pareto front of the objective against a second figure ([pareto])");
  pareto
      ->add_option("config", pareto_args.config,
                   "TOML optimisation file with a [pareto] table (see configs/pareto.toml)")
      ->required();
  pareto
      ->add_option("--set", pareto_args.sets,
                   "override a config key in every evaluation, after the file's own set "
                   "(repeatable)")
      ->allow_extra_args(false)
      ->type_name("KEY=VALUE");
  pareto->add_option("--out", pareto_args.out,
                     "write evaluations.csv (as it goes), pareto.csv, pareto.json and pareto.md "
                     "into DIR");
  pareto->add_option("--method", pareto_args.method, "epsilon or nsga2 (default: [pareto] method)")
      ->check(CLI::IsMember({"epsilon", "nsga2"}))
      ->type_name("METHOD");
  pareto
      ->add_option("--jobs", pareto_args.jobs,
                   "solves (epsilon) or evaluations (nsga2) at the same time (default: [pareto] "
                   "jobs)")
      ->check(CLI::Range(1, 4096))
      ->type_name("N");
  pareto->add_flag("--resume", pareto_args.resume,
                   "continue from DIR/evaluations.csv (needs --out): its designs are not "
                   "simulated again");
  pareto->add_flag("--plot", pareto_args.plot,
                   "draw the front (pareto.png) with gnuplot into the --out DIR");
  pareto->add_flag("--json", pareto_args.json,
                   "print the result as one JSON object on stdout (and no progress on stderr)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitBadInput;
  }

  try {
    if (keys->parsed()) return pistonopt::run_keys(keys_markdown, std::cout);
    if (simulate->parsed()) return run_simulate(args);
    if (study->parsed()) return run_study(study_args);
    if (optimise->parsed()) return run_optimise(optimise_args);
    if (pareto->parsed()) return run_pareto(pareto_args);
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitError;
  }
  return kExitError;
}

#include "app/report/sample_report.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "app/report/json_output.h"
#include "model/number_format.h"

namespace pistonopt {
namespace fs = std::filesystem;
namespace {

bool is_saltelli(const OptimiseConfig& c) { return c.sample.method == SamplingMethod::saltelli; }
bool is_morris(const OptimiseConfig& c) { return c.sample.method == SamplingMethod::morris; }

struct FigureRange {
  double min = std::numeric_limits<double>::infinity();
  double max = -std::numeric_limits<double>::infinity();
  double mean = 0.0;
  int designs = 0;
};

FigureRange range_of(const SampleOutcome& outcome, const std::string& figure) {
  FigureRange r;
  for (const Evaluation& e : outcome.designs) {
    const double value = figure_of(e, figure);
    if (!e.result.ok || !std::isfinite(value)) continue;
    r.min = std::min(r.min, value);
    r.max = std::max(r.max, value);
    r.mean += value;
    ++r.designs;
  }
  if (r.designs > 0) r.mean /= r.designs;
  return r;
}

std::string index_text(double v) { return std::isfinite(v) ? fixed("%.3f", v) : "nan"; }
std::string sig(double v) { return std::isfinite(v) ? fixed("%.4g", v) : "nan"; }

// The index of the variable with the largest total index (saltelli) or mu*
// (morris); -1 without indices.
int dominant(const OptimiseConfig& config, const FigureSensitivity& s) {
  int best = -1;
  double value = -1.0;
  for (std::size_t i = 0; i < config.variables.size(); ++i) {
    double v = -1.0;
    if (is_saltelli(config) && i < s.sobol.variables.size()) v = s.sobol.variables[i].total;
    if (is_morris(config) && i < s.morris.size()) v = s.morris[i].mu_star;
    if (std::isfinite(v) && v > value) {
      value = v;
      best = static_cast<int>(i);
    }
  }
  return best;
}

}  // namespace

std::string sensitivity_csv(const OptimiseConfig& config, const SampleOutcome& outcome) {
  std::string csv = is_saltelli(config) ? "figure,variable,first,first_low,first_high,total,"
                                          "total_low,total_high\n"
                                        : "figure,variable,mu,mu_star,sigma,effects\n";
  for (const FigureSensitivity& s : outcome.sensitivity) {
    if (!s.error.empty()) continue;
    for (std::size_t i = 0; i < config.variables.size(); ++i) {
      csv += s.figure + "," + config.variables[i].key + ",";
      if (is_saltelli(config)) {
        const SobolIndex& x = s.sobol.variables[i];
        csv += shortest(x.first) + "," + shortest(x.first_low) + "," + shortest(x.first_high) +
               "," + shortest(x.total) + "," + shortest(x.total_low) + "," +
               shortest(x.total_high) + "\n";
      } else {
        const MorrisEffect& m = s.morris[i];
        csv += shortest(m.mu) + "," + shortest(m.mu_star) + "," + shortest(m.sigma) + "," +
               std::to_string(m.effects) + "\n";
      }
    }
  }
  return csv;
}

std::string sample_json(const OptimiseConfig& config, const SampleOutcome& outcome) {
  OrderedJson doc = OrderedJson::object();
  doc["version"] = version_json();
  doc["method"] = to_string(config.sample.method);
  doc["seed"] = config.sample.seed;
  OrderedJson variables = OrderedJson::array();
  for (const auto& v : config.variables) {
    variables.push_back({{"key", v.key}, {"lower", v.lower}, {"upper", v.upper}});
  }
  doc["variables"] = variables;
  doc["designs"] = outcome.designs.size();
  doc["failed"] = outcome.failed;
  doc["stopped"] = outcome.stopped;
  OrderedJson figures = OrderedJson::array();
  for (const std::string& figure : config.sample_figures) {
    const FigureRange r = range_of(outcome, figure);
    OrderedJson f = {{"figure", figure},
                     {"designs", r.designs},
                     {"min", json_number_value(r.designs ? r.min : NAN)},
                     {"max", json_number_value(r.designs ? r.max : NAN)},
                     {"mean", json_number_value(r.designs ? r.mean : NAN)}};
    for (const FigureSensitivity& s : outcome.sensitivity) {
      if (s.figure != figure) continue;
      if (!s.error.empty()) f["sensitivity_error"] = s.error;
      if (!s.error.empty()) continue;
      OrderedJson per = OrderedJson::array();
      for (std::size_t i = 0; i < config.variables.size(); ++i) {
        OrderedJson x = {{"variable", config.variables[i].key}};
        if (is_saltelli(config)) {
          const SobolIndex& y = s.sobol.variables[i];
          x["first"] = json_number_value(y.first);
          x["first_interval"] = {json_number_value(y.first_low), json_number_value(y.first_high)};
          x["total"] = json_number_value(y.total);
          x["total_interval"] = {json_number_value(y.total_low), json_number_value(y.total_high)};
        } else {
          const MorrisEffect& m = s.morris[i];
          x["mu"] = json_number_value(m.mu);
          x["mu_star"] = json_number_value(m.mu_star);
          x["sigma"] = json_number_value(m.sigma);
        }
        per.push_back(x);
      }
      f["sensitivity"] = per;
      if (is_saltelli(config)) f["rows_used"] = s.sobol.rows_used;
    }
    figures.push_back(f);
  }
  doc["figures"] = figures;
  add_run_inputs(doc, config);
  return json_document(doc);
}

std::string sample_text(const OptimiseConfig& config, const SampleOutcome& outcome) {
  std::string out = std::to_string(outcome.designs.size()) + " designs (" +
                    to_string(config.sample.method) + ", seed " +
                    std::to_string(config.sample.seed) + "), " + std::to_string(outcome.failed) +
                    " failed" + (outcome.stopped ? ", stopped early: no indices" : "") + "\n";
  for (const std::string& figure : config.sample_figures) {
    const FigureRange r = range_of(outcome, figure);
    out += "\n" + figure + ": " + (r.designs ? sig(r.min) + " to " + sig(r.max) : "no value") +
           " over " + std::to_string(r.designs) + " designs\n";
    for (const FigureSensitivity& s : outcome.sensitivity) {
      if (s.figure != figure) continue;
      if (!s.error.empty()) {
        out += "  no indices: " + s.error + "\n";
        continue;
      }
      std::vector<std::vector<std::string>> rows;
      if (is_saltelli(config)) {
        rows.push_back({"  variable", "first order", "interval", "total", "interval"});
        for (std::size_t i = 0; i < config.variables.size(); ++i) {
          const SobolIndex& x = s.sobol.variables[i];
          rows.push_back({"  " + config.variables[i].key, index_text(x.first),
                          "[" + index_text(x.first_low) + ", " + index_text(x.first_high) + "]",
                          index_text(x.total),
                          "[" + index_text(x.total_low) + ", " + index_text(x.total_high) + "]"});
        }
      } else {
        rows.push_back({"  variable", "mu*", "mu", "sigma"});
        for (std::size_t i = 0; i < config.variables.size(); ++i) {
          const MorrisEffect& m = s.morris[i];
          rows.push_back({"  " + config.variables[i].key, sig(m.mu_star), sig(m.mu), sig(m.sigma)});
        }
      }
      out += aligned_table(rows, 1);
      const int d = dominant(config, s);
      if (d >= 0) {
        out += "  dominated by " + config.variables[static_cast<std::size_t>(d)].key +
               (is_saltelli(config) ? " (largest total index)\n" : " (largest mu*)\n");
      }
    }
  }
  return out;
}

std::vector<fs::path> write_sample_results(const fs::path& dir, const OptimiseConfig& config,
                                           const SampleOutcome& outcome) {
  fs::create_directories(dir);
  std::vector<fs::path> written;
  write_file_atomic(dir / "sample.json", sample_json(config, outcome));
  written.push_back(dir / "sample.json");
  if (is_saltelli(config) || is_morris(config)) {
    write_file_atomic(dir / "sensitivity.csv", sensitivity_csv(config, outcome));
    written.push_back(dir / "sensitivity.csv");
  }
  return written;
}

PlotReport write_sample_plot(const fs::path& dir, const OptimiseConfig& config,
                             const SampleOutcome& outcome) {
  PlotReport report;
  std::error_code ignored;
  fs::remove(dir / "sensitivity.png", ignored);
  if (!is_saltelli(config) && !is_morris(config)) {
    report.ok = true;  // nothing to draw for a plain sample
    return report;
  }
  // sensitivity_bars.csv: one block per figure with indices (two blank lines
  // between): variable number, first bar, its low, high, second bar, low, high.
  std::string csv;
  std::vector<std::string> titles;
  for (const FigureSensitivity& s : outcome.sensitivity) {
    if (!s.error.empty()) continue;
    if (!titles.empty()) csv += "\n\n";
    titles.push_back(gnuplot_enhanced_escape(s.figure));
    for (std::size_t i = 0; i < config.variables.size(); ++i) {
      if (is_saltelli(config)) {
        const SobolIndex& x = s.sobol.variables[i];
        csv += std::to_string(i) + "," + shortest(x.first) + "," + shortest(x.first_low) + "," +
               shortest(x.first_high) + "," + shortest(x.total) + "," + shortest(x.total_low) +
               "," + shortest(x.total_high) + "\n";
      } else {
        const MorrisEffect& m = s.morris[i];
        csv += std::to_string(i) + "," + shortest(m.mu_star) + "," + shortest(m.mu_star) + "," +
               shortest(m.mu_star) + "," + shortest(m.sigma) + "," + shortest(m.sigma) + "," +
               shortest(m.sigma) + "\n";
      }
    }
  }
  if (titles.empty()) {
    report.message = "no figure has indices; sensitivity.png skipped";
    return report;
  }
  write_file_atomic(dir / "sensitivity_bars.csv", csv);
  if (!gnuplot_available()) {
    report.message = "gnuplot not found (install gnuplot-nox); sensitivity.png skipped";
    return report;
  }
  GnuplotCall call("sensitivity.gp");
  call.texts("panel_titles", titles);
  std::vector<std::string> names;
  for (const auto& v : config.variables) names.push_back(gnuplot_enhanced_escape(v.key));
  call.texts("variable_names", names);
  call.integer("intervals", is_saltelli(config) ? 1 : 0);
  call.text("first_title", is_saltelli(config) ? "first order S_i" : "mu* (per range)");
  call.text("second_title", is_saltelli(config) ? "total S_{Ti}" : "sigma (per range)");
  call.text("y_label", is_saltelli(config) ? "share of the variance" : "figure per variable range");
  call.output("output", "sensitivity.png");
  return run_gnuplot(dir, "sensitivity_plot.gp", {call});
}

}  // namespace pistonopt

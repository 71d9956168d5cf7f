#include <algorithm>
#include <stdexcept>

#include "app/optimise_table.h"

namespace pistonopt {
namespace {

const std::vector<SamplingMethod>& sampling_methods() {
  static const std::vector<SamplingMethod> methods = {
      SamplingMethod::sobol, SamplingMethod::lhs, SamplingMethod::grid, SamplingMethod::saltelli,
      SamplingMethod::morris};
  return methods;
}

// levels: one integer for every variable, or an array of one per variable.
std::vector<int> read_levels(const TableReader& r, std::size_t variables) {
  const toml::node* node = r.node("levels");
  std::vector<int> levels;
  const auto level = [&r](const toml::node& n) {
    const std::optional<std::int64_t> v = n.value<std::int64_t>();
    if (!v || *v < 1 || *v > 1000) r.fail(n, "levels must be integers in [1, 1000]");
    return static_cast<int>(*v);
  };
  if (const toml::array* array = node->as_array()) {
    if (array->size() != variables) {
      r.fail(*node, "levels has " + std::to_string(array->size()) + " entries for " +
                        std::to_string(variables) +
                        " variables: give one per variable, or one integer for all");
    }
    for (const toml::node& element : *array) levels.push_back(level(element));
  } else {
    levels.push_back(level(*node));
  }
  return levels;
}

}  // namespace

void read_sample_table(const toml::table& root, const std::string& source, OptimiseConfig& config) {
  const toml::table* table = sub_table(root, "sample", source);
  config.sample_figures.clear();
  config.sample_figures.push_back(config.objective);
  for (const auto& c : config.constraints) {
    if (std::find(config.sample_figures.begin(), config.sample_figures.end(), c.figure) ==
        config.sample_figures.end()) {
      config.sample_figures.push_back(c.figure);
    }
  }
  if (table == nullptr) return;
  config.has_sample = true;
  check_known_keys<OptimiseConfigError>(*table,
                                        {"method", "designs", "levels", "morris_levels", "seed",
                                         "jobs", "bootstrap", "confidence", "figures"},
                                        source, "[sample]");
  const TableReader r(*table, source, toml_where(source, *table), "[sample]");
  SampleOptions& s = config.sample;
  if (const auto v = r.text("method")) {
    const std::optional<SamplingMethod> method = parse_sampling_method(*v);
    if (!method) {
      r.fail("method", "method = \"" + *v +
                           "\" is not known; one of: " + join_names(names_of(sampling_methods())));
    }
    s.method = *method;
  }
  if (const auto v = r.integer_in("designs", 1, 10000000)) s.designs = static_cast<int>(*v);
  if (const auto v = r.integer_in("morris_levels", 2, 1000)) {
    if (*v % 2 != 0)
      r.fail("morris_levels", "morris_levels = " + std::to_string(*v) + " must be even");
    s.morris_levels = static_cast<int>(*v);
  }
  if (const auto v = r.integer_in("seed", 0, 4294967295)) s.seed = static_cast<std::uint64_t>(*v);
  if (const auto v = r.integer_in("jobs", 1, 4096)) s.jobs = static_cast<int>(*v);
  if (const auto v = r.integer_in("bootstrap", 0, 100000)) s.bootstrap = static_cast<int>(*v);
  if (const auto v = r.real("confidence")) {
    if (!(*v > 0.0 && *v < 1.0)) r.fail("confidence", "confidence must lie in (0, 1)");
    s.confidence = *v;
  }
  if (r.node("levels") != nullptr) {
    s.levels = read_levels(r, config.variables.size());
  } else if (s.method == SamplingMethod::grid) {
    r.fail("method", "method = \"grid\" needs levels (values per variable)");
  }
  if (const toml::node* node = r.node("figures")) {
    const toml::array* array = node->as_array();
    if (array == nullptr || array->empty()) {
      r.fail(*node, "figures must be a non-empty array of figure names");
    }
    config.sample_figures.clear();
    for (const toml::node& element : *array) {
      const std::optional<std::string> name = element.value<std::string>();
      if (!name) r.fail(element, "figures must be strings");
      config.sample_figures.push_back(check_map_figure(r, "figures", *name, config));
    }
  }
  const long total = sample_size(s, static_cast<int>(config.variables.size()));
  if (total > 10000000) {
    r.fail("designs",
           "the sample has " + std::to_string(total) + " designs; at most 10000000 are allowed");
  }
}

}  // namespace pistonopt

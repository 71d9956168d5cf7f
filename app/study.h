// A parametric study: one base config and groups of cases, each case the base
// with a few "KEY=VALUE" overrides (the syntax of `pistonopt simulate --set`),
// run independently and in parallel (docs/model.md section 7, "The parametric study").
//
// Study file (TOML; configs/study.toml is the study of docs/model.md section 7):
//
//   base = "base.toml"                  # required; relative to the study file
//   set = ["numerics.step_deg = 1"]     # optional; applied to every case
//   reference = "base"                  # optional; a case drawn in every group's figures
//
//   [[group]]
//   name = "groove location"            # required, unique
//   [[group.case]]
//   name = "groove_2mm_skirt"           # required, unique in the study; [A-Za-z0-9_-]
//   description = "groove moved 2 mm towards the skirt (edge 5.04 mm)"  # optional
//   set = ["groove.edge_from_skirt_mm = 5.04"]                          # optional
//
// A case's config is the base file with, in this order, the study's `set`, the
// extra overrides of the caller (the command line's --set) and the case's own
// `set`; a later value of a key replaces an earlier one. A relative
// pressure.table in a `set` of the study file is resolved against the study
// file's directory (in an extra override: against the current directory).
//
// Errors of the study itself throw StudyError before anything runs: TOML syntax,
// unknown keys, wrong types, a missing or empty name, duplicate names, no groups
// or an empty group, a reference that names no case, a `set` entry without '=', a base config that
// does not load with the shared overrides. A case whose own config does not load is not an error of
// the study: it becomes a result with status invalid_config.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/piston_options.h"
#include "model/piston_simulation.h"
#include "optim/model_config.h"
#include "optim/study_runner.h"

namespace pistonopt {

class StudyError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct StudyCase {
  std::string name;                    // unique; also the name of its output directory
  std::size_t group = 0;               // index into Study::groups
  std::string description;             // what changed from the base, for people
  std::vector<std::string> overrides;  // the case's own "KEY=VALUE" entries
};

struct StudyGroup {
  std::string name;  // as written in the study file
  std::string slug;  // lower-case [a-z0-9_] form of the name, for file names
};

struct Study {
  std::string source;                  // the study file (labels messages)
  std::string base_config;             // path of the base config
  ModelConfig base;                    // base_config with `overrides`, read once
  std::vector<std::string> overrides;  // applied to every case before its own
  std::string reference;               // name of the case drawn in every group's figures, or empty
  std::vector<StudyGroup> groups;      // in file order
  std::vector<StudyCase> cases;        // in file order, group by group

  // Every override of case i, in the order they are applied.
  std::vector<std::string> case_overrides(std::size_t i) const;
};

// Reads and checks a study file; extra_overrides go after the study's own `set`.
Study load_study(const std::string& path, const std::vector<std::string>& extra_overrides = {});

// The same from TOML text: base_dir resolves the relative paths in it,
// source_name labels messages.
Study load_study_string(const std::string& toml_text, const std::string& base_dir,
                        const std::vector<std::string>& extra_overrides = {},
                        const std::string& source_name = "<study>");

// One case finished (or was found invalid before the run).
struct StudyProgress {
  std::size_t index = 0;     // case index
  std::size_t finished = 0;  // cases finished so far, this one included
  std::size_t total = 0;
  const StudyCase* study_case = nullptr;
  const StudyCaseResult* result = nullptr;
};
// Called from the worker threads, one call at a time (under a lock).
using StudyProgressCallback = std::function<void(const StudyProgress&)>;

// Reads the base config with the shared overrides once, sets each case's own
// overrides into a copy, and runs the cases (run_cases, optim/study_runner.h):
// on `jobs` threads, the same results for any number of jobs, an invalid case a
// result with status invalid_config, an exception of the progress callback
// rethrown.
// `simulator` as run_cases's (empty: simulate).
StudyResult run_study(const Study& study, int jobs = 0, const StudyProgressCallback& progress = {},
                      const CaseSimulator& simulator = {});
// The config of case i: the base with the case's own overrides. Throws
// ConfigError when they do not apply.
ModelConfig study_case_config(const Study& study, std::size_t i);
// Each case's options (the base with its overrides), or why they do not load.
std::vector<StudyCaseInput> study_case_inputs(const Study& study);

// A "KEY = VALUE" override from a study or optimisation file: a relative
// pressure.table there means relative to that file, so it is rewritten to an
// absolute path (the config loader resolves a --set path against the current
// directory). Any other entry is returned unchanged.
// A name that can label a directory or prefix a figure: letters, digits, '_'
// and '-', not starting with '-' (study cases, operating points).
bool valid_name(const std::string& name);

std::string resolve_table_override(const std::string& entry, const std::filesystem::path& base_dir);

}  // namespace pistonopt

// The fingerprint of a run: everything that decides the figures, the objective
// and the feasibility of its designs, kept beside its history
// (<history>.fingerprint.json) so that --resume continues only the run that
// made the history. It holds the program version, every key the resolved base
// config gives (the file's and the command line's set included) with its value,
// the pressure table's content (a checksum of its samples), the variables, the
// objective, the constraints, the lands and the warm start.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "app/optimise_config.h"
#include "app/study.h"

namespace pistonopt {

// (what, value) pairs, in a fixed order.
using Fingerprint = std::vector<std::pair<std::string, std::string>>;

Fingerprint run_fingerprint(const OptimiseConfig& config);
// What decides the cases of a study: the program, every key of its base config
// (the shared overrides applied) with the pressure table's content, and each
// case's name and overrides.
Fingerprint study_fingerprint(const Study& study);
// One "what = value" line per entry.
std::string fingerprint_text(const Fingerprint& fingerprint);

// Where the fingerprint of a history is kept.
std::filesystem::path fingerprint_path(const std::filesystem::path& history);

// Writes the fingerprint of the run that starts `history` (atomically).
void write_fingerprint(const std::filesystem::path& history, const Fingerprint& fingerprint);

// Throws HistoryError when `history` was not made by a run with this
// fingerprint: its fingerprint file is missing or unreadable, or entries
// differ (each named with both values, up to five).
void check_fingerprint(const std::filesystem::path& history, const Fingerprint& now);

}  // namespace pistonopt

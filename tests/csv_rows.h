// The rows of a CSV output file (history.csv, study.csv) without the columns
// that legitimately differ between two runs of the same input (wall times), for
// the tests that compare runs bitwise.
#pragma once

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "tests/cli_fixture.h"

namespace pistonopt_test {

// The fields of a CSV line (a quoted field may hold commas; quotes are kept).
inline std::vector<std::string> csv_fields(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (const char c : line) {
    if (c == '"') quoted = !quoted;
    if (c == ',' && !quoted) {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  return fields;
}

// The complete lines of a CSV file (header first) without the columns named in
// `dropped`. A last line without its newline (a row being written when the run
// was killed) is not complete and not returned.
inline std::vector<std::string> csv_rows(const std::filesystem::path& path,
                                         const std::vector<std::string>& dropped = {
                                             "wall_time_s", "evaluation_time_s"}) {
  const std::string text = read(path);
  std::vector<std::string> rows;
  std::vector<bool> drop;
  std::size_t pos = 0;
  for (std::size_t nl = text.find('\n'); nl != std::string::npos; nl = text.find('\n', pos)) {
    const std::vector<std::string> fields = csv_fields(text.substr(pos, nl - pos));
    pos = nl + 1;
    if (drop.empty()) {
      for (const auto& name : fields) {
        drop.push_back(std::find(dropped.begin(), dropped.end(), name) != dropped.end());
      }
    }
    std::string row;
    for (std::size_t i = 0; i < fields.size(); ++i) {
      if (i < drop.size() && drop[i]) continue;
      row += (i == 0 ? "" : ",") + fields[i];
    }
    rows.push_back(row);
  }
  return rows;
}

}  // namespace pistonopt_test

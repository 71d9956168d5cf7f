// The fingerprint of a run (app/fingerprint.h): the same problem checks clean;
// another pressure table's content (same file name, one sample changed), another
// key value and another constraint limit are each named; a missing fingerprint
// file is refused.
#include "app/fingerprint.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "app/history.h"
#include "app/optimise_config.h"

namespace pistonopt {
namespace {

namespace fs = std::filesystem;

OptimiseConfig config(const std::string& extra = "", double film_limit = 1.5) {
  return load_optimise_config_string(
      "base = \"base_table.toml\"\n" + extra +
          "[[variable]]\nkey = \"groove.width_mm\"\nlower = 1\nupper = 8\n"
          "[objective]\nfigure = \"power_total_W\"\n"
          "[[constraint]]\nfigure = \"min_film_um\"\nmin = " +
          std::to_string(film_limit) + "\nreason = \"test\"\n",
      std::string(PISTONOPT_SOURCE_DIR "/configs"), {}, "fingerprint.toml");
}

std::string refusal(const fs::path& history, const OptimiseConfig& now) {
  try {
    check_fingerprint(history, run_fingerprint(now));
  } catch (const HistoryError& e) {
    return e.what();
  }
  return "";
}

TEST(Fingerprint, NamesWhatDecidesTheFigures) {
  const fs::path dir =
      fs::temp_directory_path() / ("pistonopt_fingerprint_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path history = dir / "history.csv";
  const OptimiseConfig base = config();
  ASSERT_FALSE(base.base_model.pressure_table.absolute_Pa.empty());
  write_fingerprint(history, run_fingerprint(base));
  EXPECT_EQ(refusal(history, base), "");

  OptimiseConfig other_table = base;
  other_table.base_model.pressure_table.absolute_Pa[3] *= 1.0 + 1e-12;
  EXPECT_NE(refusal(history, other_table).find("pressure table content"), std::string::npos);

  const std::string oil =
      refusal(history, config("set = [\"lubricant.viscosity_Pa_s = 0.004\"]\n"));
  EXPECT_NE(oil.find("lubricant.viscosity_Pa_s = 0.004 (the history's run: "), std::string::npos)
      << oil;
  EXPECT_NE(refusal(history, config("", 1.6)).find("constraint 1 = min_film_um >= 1.6"),
            std::string::npos);

  fs::remove(fingerprint_path(history));
  EXPECT_NE(refusal(history, base).find("history.csv.fingerprint.json"), std::string::npos);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace pistonopt

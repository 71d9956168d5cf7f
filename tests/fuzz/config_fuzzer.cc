// libFuzzer target: the three TOML loaders — model config, study
// file, optimisation file — on arbitrary bytes. Each must either return or throw
// its own error type (which the command line turns into exit code 2); any other
// exception, a crash or a sanitizer report is a bug. Relative paths in the input
// (base = "base.toml", pressure.table = "pressure_r600a_lbp.csv") resolve
// against configs/, so the seed corpus configs/*.toml loads as it is.
#include <cstddef>
#include <cstdint>
#include <string>

#include "app/config.h"
#include "app/optimise_config.h"
#include "app/study.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  // Paths into the pseudo file systems could name endless or huge "regular"
  // files (/proc/kcore, /dev/zero through a symlink); they are not config inputs.
  for (const char* special : {"/proc", "/dev", "/sys"}) {
    if (text.find(special) != std::string::npos) return 0;
  }
  const std::string dir = PISTONOPT_SOURCE_DIR "/configs";
  try {
    (void)pistonopt::load_config_string(text, dir, {}, "<fuzz>");
  } catch (const pistonopt::ConfigError&) {
  }
  try {
    (void)pistonopt::load_study_string(text, dir, {}, "<fuzz>");
  } catch (const pistonopt::StudyError&) {
  }
  try {
    (void)pistonopt::load_optimise_config_string(text, dir, {}, "<fuzz>");
  } catch (const pistonopt::OptimiseConfigError&) {
  }
  return 0;
}

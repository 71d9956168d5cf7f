#include "app/commands/worker_command.h"

#include <exception>
#include <optional>

#include "app/cluster/pool.h"
#include "app/cluster/spread.h"
#include "app/fingerprint.h"
#include "app/study.h"

namespace pistonopt::cli {

int serve_run_file(const RunFileArgs& args) {
  std::optional<pistonopt::OptimiseConfig> config;
  try {
    config = pistonopt::load_optimise_config(args.config, args.sets);
  } catch (const std::exception& e) {
    cluster::refuse(e.what());
    return kExitOk;  // rank 0 reports it
  }
  cluster::serve(fingerprint_text(run_fingerprint(*config)), rank_slots(args.jobs),
                 cluster::design_handler(design_evaluator(*config)));
  return kExitOk;
}

int serve_study(const StudyArgs& args) {
  std::optional<pistonopt::Study> study;
  try {
    study = pistonopt::load_study(args.study, args.sets);
  } catch (const std::exception& e) {
    cluster::refuse(e.what());
    return kExitOk;
  }
  cluster::serve(fingerprint_text(study_fingerprint(*study)), rank_slots(args.jobs),
                 cluster::case_handler(study_case_inputs(*study)));
  return kExitOk;
}

}  // namespace pistonopt::cli

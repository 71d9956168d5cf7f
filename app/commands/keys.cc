#include "app/commands/keys.h"

#include <string>
#include <vector>

#include "app/output.h"
#include "optim/key_registry.h"

namespace pistonopt {

int run_keys(bool markdown, std::ostream& out) {
  if (markdown) {
    out << registry_markdown();
    return 0;
  }
  std::vector<std::vector<std::string>> rows = {{"key", "type", "allowed", "default"}};
  for (const KeySpec& spec : key_registry()) {
    rows.push_back({spec.name, to_string(spec.type), spec.allowed(), spec.when_not_given()});
  }
  out << aligned_table(rows, 4);
  return 0;
}

}  // namespace pistonopt

// What `pistonopt --version` prints: the program's version, the git commit it
// was built from (with "+ changes" when the working tree differed from it),
// the compiler and the version of every library it is built with.
#pragma once

#include <string>

namespace pistonopt {

// "0.1.0".
std::string program_version();
// The commit's hash ("unknown" outside a git checkout), "+ changes" appended
// when the tree had uncommitted changes when it was built.
std::string build_commit();
// What every JSON output records as its "version": "0.1.0, commit <hash>".
std::string version_label();
// The lines of --version, each ending in a newline.
std::string version_text();

}  // namespace pistonopt

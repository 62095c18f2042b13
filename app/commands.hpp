#pragma once
// CLI subcommands. Each takes the arguments after its name and returns the process exit code.

#include <string>
#include <vector>

namespace haptoscope::app {

int run_record(const std::vector<std::string>& args);
int run_session(const std::vector<std::string>& args);  // session info | session export
int run_db(const std::vector<std::string>& args);       // db build | db info
int run_features(const std::vector<std::string>& args);
int run_run(const std::vector<std::string>& args);  // run SESSION --db DB ...

}  // namespace haptoscope::app

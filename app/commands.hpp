#pragma once
// CLI subcommands. Each takes the arguments after its name and returns the process exit code.

#include <string>
#include <vector>

namespace haptoscope::app {

int run_record(const std::vector<std::string>& args);
int run_session(const std::vector<std::string>& args);  // session info | session export
int run_db(const std::vector<std::string>& args);       // db build | db info
int run_features(const std::vector<std::string>& args);
int run_run(const std::vector<std::string>& args);       // run SESSION --db DB ...
int run_eval(const std::vector<std::string>& args);      // eval --db DB SESSION... | eval --merge
int run_annotate(const std::vector<std::string>& args);  // annotate SESSION ...
int run_view(const std::vector<std::string>& args);      // view [SESSION] [--db DB]
int run_render(const std::vector<std::string>& args);    // render SESSION --db DB --step K --out PNG
int run_figure(const std::vector<std::string>& args);    // figure RECIPE.json [--out FILE]

}  // namespace haptoscope::app

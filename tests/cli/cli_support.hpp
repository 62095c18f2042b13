#pragma once
// Shared helpers of the CLI tests: run the haptoscope executable as a user would, write small meshes.

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace haptoscope::cli_test {

struct CommandRun {
  int exit_code = -1;
  std::string output;  // stdout, and stderr too unless run apart
  std::string err;     // stderr when run apart
};

inline CommandRun run_command(const std::string& cmd) {
  CommandRun r;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), pipe)) r.output += buf.data();
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// `haptoscope ARGS` with stdout and stderr together in output.
inline CommandRun run_haptoscope(const std::string& args) {
  return run_command(std::string(HAPTOSCOPE_EXE) + " " + args + " 2>&1");
}

// `haptoscope ARGS` with stderr apart (--json must print pure JSON on stdout); scratch holds stderr.
inline CommandRun run_haptoscope_apart(const std::string& args, const std::filesystem::path& scratch) {
  const std::filesystem::path err_file = scratch / "stderr.txt";
  CommandRun r = run_command(std::string(HAPTOSCOPE_EXE) + " " + args + " 2>" + err_file.string());
  std::ifstream in(err_file);
  std::stringstream ss;
  ss << in.rdbuf();
  r.err = ss.str();
  return r;
}

// An axis-aligned box of half sides hx, hy, hz (in the file's units) as OBJ quads, outward wound.
inline void write_box_obj(const std::filesystem::path& p, double hx, double hy, double hz) {
  std::ofstream obj(p);
  for (int i = 0; i < 8; ++i)
    obj << "v " << ((i & 1) ? hx : -hx) << " " << ((i & 2) ? hy : -hy) << " " << ((i & 4) ? hz : -hz) << "\n";
  obj << "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
}

}  // namespace haptoscope::cli_test

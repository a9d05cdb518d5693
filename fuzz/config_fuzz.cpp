// Fuzz target: the --config reader of every executable (formsim::cli::add_config_option: the bounds,
// then CLI11's TOML reader and its mapping of [sections] onto subcommands). The input is the file's
// text; the command line is `--config FILE` on an App with the formation processes' options
// (apps/process) and a two-level subcommand like `formsim env igrf`. Every input must parse or end
// in a CLI11 ParseError whose printed line (cli::one_line) is one line.
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "apps/cli/cli.hpp"
#include "apps/process/process_cli.hpp"
#include "fuzz/fuzz.hpp"

namespace {

// One scratch file per fuzzing process, rewritten for every input (CLI11 reads --config from a file).
const std::string& scratch_file() {
  static const std::string path = [] {
    char name[] = "/tmp/formsim-config-fuzz-XXXXXX";
    const int fd = ::mkstemp(name);
    if (fd < 0) formsim::fuzz::fail("cannot create a scratch file");
    ::close(fd);
    return std::string(name);
  }();
  return path;
}

struct Cleanup {
  ~Cleanup() { std::remove(scratch_file().c_str()); }
} cleanup;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  {
    std::ofstream out(scratch_file(), std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  CLI::App app{"config fuzz", "formsim-fuzz"};
  formsim::process::ProcessOptions o;
  formsim::process::add_process_options(app, o, "formsim-fuzz", "nothing");
  CLI::App* env = app.add_subcommand("env", "");
  CLI::App* igrf = env->add_subcommand("igrf", "");
  double lat = 0.0;
  double lon = 0.0;
  bool text = false;
  igrf->add_option("--lat", lat)->check(CLI::Range(-90.0, 90.0));
  igrf->add_option("--lon", lon);
  igrf->add_flag("--text", text);
  std::string config = scratch_file();
  std::string flag = "--config";
  std::string program = "formsim-fuzz";
  char* argv[] = {program.data(), flag.data(), config.data()};
  try {
    app.parse(3, argv);
  } catch (const CLI::ParseError& e) {
    formsim::fuzz::require_one_line(formsim::cli::one_line(e.what()), 460);  // 400 + "... (N bytes)"
  }
  return 0;
}

#pragma once
// What every formsim command line shares beyond CLI11 itself: a bounded --config reader, integer
// options read as decimal only, and error lines cut to one readable line.
#include <CLI/CLI.hpp>

#include <cstdint>
#include <string>
#include <string_view>

namespace formsim::cli {

// --config FILE (TOML, keys are the long option names, one [section] per subcommand), a misspelt key
// an error. The file is checked before CLI11 reads it: at most 1 MiB and keys or [sections] of at
// most 8 dotted parts (CLI11 takes time and memory quadratic in the depth of a section: 16 KB of
// nesting took 6.4 s and 2 GB, 80 KB ended in std::bad_alloc).
void add_config_option(CLI::App& app, const std::string& help);

// An integer option's value as decimal digits in [lo, hi] ("-" allowed when lo < 0). CLI11 alone
// reads with strtoll base 0 and clamps: 0x10 was 16, 010 was 8 and 99999999999999999999 became
// 9223372036854775807 without a word. The value is passed on in canonical decimal, so it must be
// added with Option::transform (a check() may not change the value).
CLI::Validator decimal_range(std::int64_t lo, std::int64_t hi);

// A double option's value that is a finite number > 0 (timeouts, periods, speeds), or >= 0 with
// allow_zero. CLI::PositiveNumber and CLI::Range let NaN through (every comparison with NaN is
// false) and infinity through: `--loss-timeout nan` disabled the loss detection.
CLI::Validator positive_finite(bool allow_zero = false);
// A double option's value that is finite and in [lo, hi] (NaN is not).
CLI::Validator finite_range(double lo, double hi);

// Claims the outputs called `name` in OUT (stats/<name>.json, its telemetry, its log; "launcher" for a whole `formsim run`) for this
// process: an flock on OUT/.owners/<name>, held until the process ends (the kernel drops it when the
// process dies, so a restarted process can claim it again). Returns 0 when this process holds it,
// else the pid of the process that does (-1 if the claim file cannot be used). Idempotent.
long claim_output(const std::string& out_dir, const std::string& name);

// `what` as one line (line ends become spaces) of at most `max_bytes` (cut on a UTF-8 boundary,
// with the full size): what an error line may echo of the user's input.
std::string one_line(std::string_view what, std::size_t max_bytes = 400);

}  // namespace formsim::cli

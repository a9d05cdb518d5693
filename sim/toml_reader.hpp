#pragma once
// Checked reading of TOML scenario files: every value is read through a TableReader that knows
// its file and key path, so every error names file, line, key and problem, and keys that were
// never read are reported as unknown (a typo must not be silently ignored).
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace toml {
inline namespace v3 {
class table;
class node;
}  // namespace v3
}  // namespace toml

namespace formsim::sim {

// At most `max_bytes` of `text`, cut on a UTF-8 boundary, with "... (N bytes)" when cut: what an error
// message may echo of a user's key or value (a 5 MB key must not become a 5 MB error line).
std::string cut_for_message(std::string_view text, std::size_t max_bytes = 80);

// Bounds checked on a TOML text before it is parsed. toml++ recurses once per part of a dotted key or
// table header when it builds and destroys the tables: a 100 000-part header overflowed the stack.
struct TomlLimits {
  std::size_t max_bytes = 1u << 20;  // 1 MiB: the largest shipped scenario is under 16 KB
  int max_key_parts = 16;            // parts of one dotted key or header ([a.b.c] has 3)
};
// Empty when `text` is within `limits`, else {line, problem}.
struct TomlBoundsProblem {
  int line;
  std::string problem;
};
std::optional<TomlBoundsProblem> toml_bounds_problem(std::string_view text, const TomlLimits& limits);

// "<file>:<line>: <key>: <problem>" (key and problem cut to a readable length)
class ScenarioError : public std::runtime_error {
 public:
  ScenarioError(const std::string& file, int line, const std::string& key, const std::string& problem);
  const std::string& file() const { return file_; }
  const std::string& key() const { return key_; }
  const std::string& problem() const { return problem_; }
  int line() const { return line_; }
  bool unknown_key() const { return unknown_key_; }  // thrown by TableReader::reject_unknown_keys

 private:
  friend class TableReader;
  bool unknown_key_ = false;
  std::string file_;
  std::string key_;
  std::string problem_;
  int line_;
};

class TomlDocument;

class TableReader {
 public:
  TableReader(const TomlDocument& doc, const toml::table& table, std::string path);

  bool has(const std::string& key) const;

  double number(const std::string& key) const;  // integers accepted
  double number(const std::string& key, double fallback) const;
  std::int64_t integer(const std::string& key) const;
  std::int64_t integer(const std::string& key, std::int64_t fallback) const;
  bool boolean(const std::string& key, bool fallback) const;
  std::string string(const std::string& key) const;
  std::string string(const std::string& key, const std::string& fallback) const;
  // One of `allowed`; the error lists them.
  std::string choice(const std::string& key, const std::vector<std::string>& allowed,
                     const std::string& fallback) const;
  std::vector<double> numbers(const std::string& key, std::size_t expected_size) const;  // 0 = any size
  std::vector<double> numbers(const std::string& key, std::size_t expected_size,
                              const std::vector<double>& fallback) const;
  std::vector<std::vector<double>> number_rows(const std::string& key, std::size_t row_size) const;
  std::vector<std::string> strings(const std::string& key, const std::vector<std::string>& fallback) const;

  std::optional<TableReader> table(const std::string& key) const;
  TableReader required_table(const std::string& key) const;
  std::vector<TableReader> tables(const std::string& key) const;  // array of tables; empty if absent

  // Errors located at this table or one of its keys.
  [[noreturn]] void fail(const std::string& key, const std::string& problem) const;
  // Reports the first key of this table that no accessor asked for, with the nearest key that was
  // asked for when one is close ("did you mean duration_s?").
  void reject_unknown_keys() const;

  const std::string& path() const { return path_; }

 private:
  const toml::node* find(const std::string& key) const;
  std::string key_path(const std::string& key) const;
  int line_of(const std::string& key) const;

  const TomlDocument* doc_;
  const toml::table* table_;
  std::string path_;
  std::shared_ptr<std::set<std::string>> used_;
};

// Owns the parsed file. Parse errors, and texts beyond TomlLimits (checked before parsing), become
// ScenarioError with the line.
class TomlDocument {
 public:
  // Runs `read` (a reader that ends each table with reject_unknown_keys) so that a misspelt key is
  // reported before any other problem: when `read` fails on a key's value, that key is left out and
  // `read` runs again, until it succeeds, fails where nothing can be left out, or meets an unknown key
  // — which is then the error; otherwise the first error is. (A typo `duraton_s` used to surface as
  // "steady_state_start_s: must be before duration_s", about the key whose default it left.)
  template <class Read>
  auto read_unknown_keys_first(Read&& read) -> decltype(read(*this));

  static TomlDocument from_file(const std::string& path, const TomlLimits& limits = {});
  static TomlDocument from_string(const std::string& text, const std::string& name, const TomlLimits& limits = {});
  ~TomlDocument();
  TomlDocument(TomlDocument&&) noexcept;
  TomlDocument& operator=(TomlDocument&&) noexcept;

  TableReader root() const;
  const std::string& file() const { return file_; }

  // `--set KEY=VALUE` (sim/toml_override.cpp): puts VALUE (TOML: 0.5, "x", [1, 2], true; a bare
  // word is a string) at the dotted KEY, creating tables on the way. A number after an array of
  // tables selects the element whose `id` is that number (vehicle.2.estimator.drift). Errors in the
  // path are ScenarioError("--set", …); a value the readers then refuse is reported as "--set".
  void set(const std::string& dotted_key, const std::string& value);

 private:
  friend class TableReader;
  TomlDocument(std::unique_ptr<toml::table> table, std::string file);
  // Removes the key the last TableReader::fail named; false when there is none to remove.
  bool erase_failed_key();
  std::unique_ptr<toml::table> table_;
  std::string file_;
  mutable const toml::table* failed_table_ = nullptr;
  mutable std::string failed_key_;
  std::set<const toml::node*> overridden_;  // values put by set(): errors on them name "--set"
};

template <class Read>
auto TomlDocument::read_unknown_keys_first(Read&& read) -> decltype(read(*this)) {
  std::optional<ScenarioError> first;
  for (int pass = 0; pass < 256; ++pass) {  // each pass removes one key; 256 bounds a pathological file
    try {
      auto result = read(*this);
      if (!first) return result;
      break;
    } catch (const ScenarioError& e) {
      if (e.unknown_key()) throw;
      if (!first) first = e;
      if (!erase_failed_key()) break;
    }
  }
  throw *first;
}

}  // namespace formsim::sim

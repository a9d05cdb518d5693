#include "sim/toml_reader.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

namespace formsim::sim {

std::string cut_for_message(std::string_view text, std::size_t max_bytes) {
  if (text.size() <= max_bytes) return std::string(text);
  std::size_t cut = max_bytes;
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;  // not inside a UTF-8 sequence
  return std::string(text.substr(0, cut)) + "... (" + std::to_string(text.size()) + " bytes)";
}

std::optional<TomlBoundsProblem> toml_bounds_problem(std::string_view text, const TomlLimits& limits) {
  if (text.size() > limits.max_bytes)
    return TomlBoundsProblem{0, std::to_string(text.size()) + " bytes; at most " + std::to_string(limits.max_bytes)};
  // A lexical pass: skips strings and comments, and counts the dots of one key or header (reset at
  // '=', ',', '{', '}' and line ends). A dot between two digits is a number's (1.5, 00:00:00.5).
  enum class In { kCode, kComment, kBasic, kLiteral, kMultiBasic, kMultiLiteral } in = In::kCode;
  int line = 1;
  int dots = 0;
  const std::size_t n = text.size();
  const auto at = [&](std::size_t i) { return i < n ? text[i] : '\0'; };
  const auto digit = [](char c) { return c >= '0' && c <= '9'; };
  for (std::size_t i = 0; i < n; ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      if (in == In::kComment || in == In::kBasic || in == In::kLiteral) in = In::kCode;  // (unterminated: toml++ says so)
      if (in == In::kCode) dots = 0;
      continue;
    }
    switch (in) {
      case In::kComment: break;
      case In::kBasic:
        if (c == '\\') ++i;  // (a basic string cannot hold a line end)
        else if (c == '"') in = In::kCode;
        break;
      case In::kLiteral:
        if (c == '\'') in = In::kCode;
        break;
      case In::kMultiBasic:
        if (c == '\\') line += at(++i) == '\n' ? 1 : 0;
        else if (c == '"' && at(i + 1) == '"' && at(i + 2) == '"') in = In::kCode, i += 2;
        break;
      case In::kMultiLiteral:
        if (c == '\'' && at(i + 1) == '\'' && at(i + 2) == '\'') in = In::kCode, i += 2;
        break;
      case In::kCode:
        if (c == '#') in = In::kComment;
        else if (c == '"') in = at(i + 1) == '"' && at(i + 2) == '"' ? (i += 2, In::kMultiBasic) : In::kBasic;
        else if (c == '\'') in = at(i + 1) == '\'' && at(i + 2) == '\'' ? (i += 2, In::kMultiLiteral) : In::kLiteral;
        else if (c == '=' || c == ',' || c == '{' || c == '}') dots = 0;
        else if (c == '.' && !(i > 0 && digit(text[i - 1]) && digit(at(i + 1))) && ++dots >= limits.max_key_parts)
          return TomlBoundsProblem{line, "a dotted key or table header of more than " +
                                             std::to_string(limits.max_key_parts) + " parts"};
        break;
    }
  }
  return std::nullopt;
}

namespace {
// Control characters (a line end toml++ quotes from the input: "saw 'fals\n'", found by
// fuzz/scenario_fuzz) become '?': an error is one line, and no raw byte reaches the terminal.
std::string printable(std::string text) {
  for (char& c : text)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  return text;
}

std::string format_error(const std::string& file, int line, const std::string& key, const std::string& problem) {
  std::ostringstream s;
  s << printable(cut_for_message(file, 256));
  if (line > 0) s << ':' << line;
  s << ": ";
  if (!key.empty()) s << printable(cut_for_message(key)) << ": ";
  s << printable(cut_for_message(problem, 400));
  return s.str();
}

const char* type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    default: return "a date/time";
  }
}

std::optional<double> as_number(const toml::node& n) {
  if (auto v = n.as_floating_point()) return v->get();
  if (auto v = n.as_integer()) return static_cast<double>(v->get());
  return std::nullopt;
}
}  // namespace

ScenarioError::ScenarioError(const std::string& file, int line, const std::string& key, const std::string& problem)
    : std::runtime_error(format_error(file, line, key, problem)), file_(file), key_(key), problem_(problem), line_(line) {}

TableReader::TableReader(const TomlDocument& doc, const toml::table& table, std::string path)
    : doc_(&doc), table_(&table), path_(std::move(path)), used_(std::make_shared<std::set<std::string>>()) {}

const toml::node* TableReader::find(const std::string& key) const {
  used_->insert(key);
  return table_->get(key);
}

bool TableReader::has(const std::string& key) const { return table_->contains(key); }

std::string TableReader::key_path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

int TableReader::line_of(const std::string& key) const {
  if (const toml::node* n = key.empty() ? nullptr : table_->get(key)) return static_cast<int>(n->source().begin.line);
  return static_cast<int>(table_->source().begin.line);
}

void TableReader::fail(const std::string& key, const std::string& problem) const {
  doc_->failed_table_ = table_;
  doc_->failed_key_ = key;
  const toml::node* n = key.empty() ? nullptr : table_->get(key);
  if (n && doc_->overridden_.count(n)) throw ScenarioError("--set", 0, key_path(key), problem);
  throw ScenarioError(doc_->file(), line_of(key), key.empty() ? path_ : key_path(key), problem);
}

double TableReader::number(const std::string& key) const {
  const toml::node* n = find(key);
  if (!n) fail(key, "missing (a number is required)");
  auto v = as_number(*n);
  if (!v) fail(key, std::string("must be a number, got ") + type_name(*n));
  if (!std::isfinite(*v)) fail(key, "must be finite");
  return *v;
}

double TableReader::number(const std::string& key, double fallback) const {
  return has(key) ? number(key) : (used_->insert(key), fallback);
}

std::int64_t TableReader::integer(const std::string& key) const {
  const toml::node* n = find(key);
  if (!n) fail(key, "missing (an integer is required)");
  auto v = n->as_integer();
  if (!v) fail(key, std::string("must be an integer, got ") + type_name(*n));
  return v->get();
}

std::int64_t TableReader::integer(const std::string& key, std::int64_t fallback) const {
  return has(key) ? integer(key) : (used_->insert(key), fallback);
}

bool TableReader::boolean(const std::string& key, bool fallback) const {
  const toml::node* n = find(key);
  if (!n) return fallback;
  auto v = n->as_boolean();
  if (!v) fail(key, std::string("must be true or false, got ") + type_name(*n));
  return v->get();
}

std::string TableReader::string(const std::string& key) const {
  const toml::node* n = find(key);
  if (!n) fail(key, "missing (a string is required)");
  auto v = n->as_string();
  if (!v) fail(key, std::string("must be a string, got ") + type_name(*n));
  return v->get();
}

std::string TableReader::string(const std::string& key, const std::string& fallback) const {
  return has(key) ? string(key) : (used_->insert(key), fallback);
}

std::string TableReader::choice(const std::string& key, const std::vector<std::string>& allowed,
                                const std::string& fallback) const {
  const std::string v = string(key, fallback);
  for (const auto& a : allowed)
    if (a == v) return v;
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + ("\"" + a + "\"");
  fail(key, "\"" + v + "\" is not one of " + list);
}

std::vector<double> TableReader::numbers(const std::string& key, std::size_t expected_size) const {
  const toml::node* n = find(key);
  if (!n) fail(key, "missing (an array of numbers is required)");
  const toml::array* arr = n->as_array();
  if (!arr) fail(key, std::string("must be an array of numbers, got ") + type_name(*n));
  if (expected_size != 0 && arr->size() != expected_size)
    fail(key, "must have " + std::to_string(expected_size) + " elements, has " + std::to_string(arr->size()));
  std::vector<double> out;
  out.reserve(arr->size());
  for (std::size_t i = 0; i < arr->size(); ++i) {
    auto v = as_number(*arr->get(i));
    if (!v) fail(key, "element " + std::to_string(i) + " must be a number, got " + type_name(*arr->get(i)));
    if (!std::isfinite(*v)) fail(key, "element " + std::to_string(i) + " must be finite");
    out.push_back(*v);
  }
  return out;
}

std::vector<double> TableReader::numbers(const std::string& key, std::size_t expected_size,
                                         const std::vector<double>& fallback) const {
  return has(key) ? numbers(key, expected_size) : (used_->insert(key), fallback);
}

std::vector<std::vector<double>> TableReader::number_rows(const std::string& key, std::size_t row_size) const {
  const toml::node* n = find(key);
  if (!n) fail(key, "missing (an array of arrays is required)");
  const toml::array* arr = n->as_array();
  if (!arr) fail(key, std::string("must be an array of arrays, got ") + type_name(*n));
  std::vector<std::vector<double>> rows;
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const toml::array* row = arr->get(i)->as_array();
    if (!row) fail(key, "element " + std::to_string(i) + " must be an array");
    if (row_size != 0 && row->size() != row_size)
      fail(key, "element " + std::to_string(i) + " must have " + std::to_string(row_size) + " numbers");
    std::vector<double> r;
    for (std::size_t j = 0; j < row->size(); ++j) {
      auto v = as_number(*row->get(j));
      if (!v || !std::isfinite(*v))
        fail(key, "element " + std::to_string(i) + "[" + std::to_string(j) + "] must be a finite number");
      r.push_back(*v);
    }
    rows.push_back(std::move(r));
  }
  return rows;
}

std::vector<std::string> TableReader::strings(const std::string& key, const std::vector<std::string>& fallback) const {
  const toml::node* n = find(key);
  if (!n) return fallback;
  const toml::array* arr = n->as_array();
  if (!arr) fail(key, std::string("must be an array of strings, got ") + type_name(*n));
  std::vector<std::string> out;
  for (std::size_t i = 0; i < arr->size(); ++i) {
    auto v = arr->get(i)->as_string();
    if (!v) fail(key, "element " + std::to_string(i) + " must be a string");
    out.push_back(v->get());
  }
  return out;
}

std::optional<TableReader> TableReader::table(const std::string& key) const {
  const toml::node* n = find(key);
  if (!n) return std::nullopt;
  const toml::table* t = n->as_table();
  if (!t) fail(key, std::string("must be a table, got ") + type_name(*n));
  return TableReader(*doc_, *t, key_path(key));
}

TableReader TableReader::required_table(const std::string& key) const {
  auto t = table(key);
  if (!t) fail(key, "missing (a [" + key_path(key) + "] table is required)");
  return *t;
}

std::vector<TableReader> TableReader::tables(const std::string& key) const {
  const toml::node* n = find(key);
  std::vector<TableReader> out;
  if (!n) return out;
  const toml::array* arr = n->as_array();
  if (!arr || !arr->is_array_of_tables()) fail(key, "must be an array of tables ([[" + key_path(key) + "]])");
  for (std::size_t i = 0; i < arr->size(); ++i)
    out.emplace_back(*doc_, *arr->get(i)->as_table(), key_path(key) + "[" + std::to_string(i) + "]");
  return out;
}

namespace {
// Levenshtein distance, stopping early: only distances up to `limit` matter.
std::size_t edit_distance(const std::string& a, const std::string& b, std::size_t limit) {
  if (a.size() > b.size() + limit || b.size() > a.size() + limit) return limit + 1;
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}
}  // namespace

void TableReader::reject_unknown_keys() const {
  for (const auto& [k, v] : *table_) {
    const std::string key(k.str());
    if (used_->count(key)) continue;
    std::string hint = "check the spelling; see";
    if (key.size() <= 64) {  // a suggestion for what could be a typo, not for any long string
      const std::size_t limit = std::max<std::size_t>(1, key.size() / 3);
      std::size_t best = limit + 1;
      for (const std::string& known : *used_) {
        const std::size_t d = edit_distance(key, known, limit);
        if (d < best) best = d, hint = "did you mean " + known + "? See";
      }
    }
    const bool set = doc_->overridden_.count(&v) > 0;
    ScenarioError e(set ? "--set" : doc_->file(), set ? 0 : static_cast<int>(v.source().begin.line), key_path(key),
                    "unknown key (" + hint + " scenarios/README.md for the format)");
    e.unknown_key_ = true;
    throw e;
  }
}

TomlDocument::TomlDocument(std::unique_ptr<toml::table> table, std::string file)
    : table_(std::move(table)), file_(std::move(file)) {}
TomlDocument::~TomlDocument() = default;
TomlDocument::TomlDocument(TomlDocument&&) noexcept = default;
TomlDocument& TomlDocument::operator=(TomlDocument&&) noexcept = default;

TomlDocument TomlDocument::from_file(const std::string& path, const TomlLimits& limits) {
  // The size is checked before the file is read, the rest on the text before it is parsed.
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) throw ScenarioError(path, 0, "", "cannot read the file (" + ec.message() + ")");
  if (size > limits.max_bytes)
    throw ScenarioError(path, 0, "", "too large: " + std::to_string(size) + " bytes; at most " + std::to_string(limits.max_bytes));
  std::ifstream in(path, std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in && !in.eof()) throw ScenarioError(path, 0, "", "cannot read the file");
  return from_string(text, path, limits);
}

TomlDocument TomlDocument::from_string(const std::string& text, const std::string& name, const TomlLimits& limits) {
  if (const auto p = toml_bounds_problem(text, limits)) throw ScenarioError(name, p->line, "", "too large or too deep: " + p->problem);
  try {
    return TomlDocument(std::make_unique<toml::table>(toml::parse(text, name)), name);
  } catch (const toml::parse_error& e) {
    throw ScenarioError(name, static_cast<int>(e.source().begin.line), "", "TOML syntax error: " + std::string(e.description()));
  }
}

TableReader TomlDocument::root() const { return TableReader(*this, *table_, ""); }

bool TomlDocument::erase_failed_key() {
  if (!failed_table_ || failed_key_.empty() || !failed_table_->contains(failed_key_)) return false;
  // The tables are this document's own (table_ owns them all); readers hold them as const.
  const_cast<toml::table*>(failed_table_)->erase(failed_key_);
  failed_table_ = nullptr;
  return true;
}

}  // namespace formsim::sim

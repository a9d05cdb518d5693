// TomlDocument::set — the `--set KEY=VALUE` overrides (declared in sim/toml_reader.hpp). The value
// goes into the parsed document before the scenario reader runs, so it is validated exactly like
// the file's own value; set() only checks that the path can hold it.
#include <toml++/toml.h>

#include <cctype>
#include <string>
#include <vector>

#include "sim/toml_reader.hpp"

namespace formsim::sim {
namespace {

std::vector<std::string> split_key(const std::string& dotted) {
  std::vector<std::string> parts;
  std::string part;
  for (char c : dotted) {
    if (c == '.') {
      parts.push_back(part);
      part.clear();
    } else {
      part += c;
    }
  }
  parts.push_back(part);
  return parts;
}

bool all_digits(const std::string& s) {
  if (s.empty() || s.size() > 18) return false;
  for (char c : s)
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
  return true;
}

// VALUE as TOML; a text that is not a TOML value (variable, mekf) is a string.
toml::table parse_value(const std::string& value) {
  try {
    const std::string text = "v = " + value;
    return toml::parse(std::string_view(text), std::string_view("--set"));
  } catch (const toml::parse_error&) {
    toml::table t;
    t.insert("v", value);
    return t;
  }
}

// The element of the array of tables `arr` (at `where`) whose id is `id`.
toml::table* element_with_id(toml::array& arr, const std::string& id, const std::string& key, const std::string& where) {
  const std::int64_t want = std::stoll(id);
  for (toml::node& e : arr) {
    toml::table* t = e.as_table();
    if (!t) continue;
    const toml::node* i = t->get("id");
    if (i && i->as_integer() && i->as_integer()->get() == want) return t;
  }
  throw ScenarioError("--set", 0, key, "no [[" + where + "]] with id = " + id);
}

}  // namespace

void TomlDocument::set(const std::string& dotted_key, const std::string& value) {
  const std::vector<std::string> parts = split_key(dotted_key);
  if (parts.size() > 16) throw ScenarioError("--set", 0, cut_for_message(dotted_key), "more than 16 parts");
  for (const std::string& p : parts)
    if (p.empty()) throw ScenarioError("--set", 0, dotted_key, "empty part in the dotted key (KEY=VALUE, e.g. vehicle.1.estimator.drift=false)");
  toml::table* at = table_.get();
  std::string where;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    const std::string& p = parts[i];
    toml::node* n = at->get(p);
    if (!n) {
      at = at->insert_or_assign(p, toml::table{}).first->second.as_table();
    } else if (n->is_table()) {
      at = n->as_table();
    } else if (n->is_array_of_tables()) {
      if (i + 2 >= parts.size() || !all_digits(parts[i + 1]))
        throw ScenarioError("--set", 0, dotted_key,
                            "'" + p + "' is an array of tables: name the element by its id (" + p + ".<id>.…)");
      at = element_with_id(*n->as_array(), parts[i + 1], dotted_key, where.empty() ? p : where + "." + p);
      where += (where.empty() ? "" : ".") + p;
      ++i;
      continue;
    } else {
      throw ScenarioError("--set", 0, dotted_key, "'" + p + "' is a value, not a table");
    }
    where += (where.empty() ? "" : ".") + p;
  }
  toml::table parsed = parse_value(value);
  toml::node* v = parsed.get("v");
  if (!v || parsed.size() != 1) throw ScenarioError("--set", 0, dotted_key, "the value must be one TOML value");
  const std::string& last = parts.back();
  const toml::node* existing = at->get(last);
  if (existing && existing->is_table()) throw ScenarioError("--set", 0, dotted_key, "is a table; set one of its keys");
  v->visit([&](auto&& typed) {  // toml++ inserts typed nodes (a node& would be copied as a node)
    auto it = at->insert_or_assign(last, std::move(typed)).first;
    overridden_.insert(&it->second);
  });
}

}  // namespace formsim::sim

// core/src/config.cpp -- schema-checked TOML configuration.
#include "core/config.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>

#include "core/error.hpp"

namespace core {
namespace {

// Splits "a.b.c" into {"a", "b", "c"}.
std::vector<std::string> split_key(std::string_view key) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    auto dot = key.find('.', start);
    parts.emplace_back(key.substr(start, dot - start));
    if (dot == std::string_view::npos) break;
    start = dot + 1;
  }
  return parts;
}

std::string type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "true or false";
    case toml::node_type::array: return "an array";
    case toml::node_type::table: return "a table";
    default: return "a date or time";
  }
}

std::string node_to_text(const toml::node& n) {
  std::ostringstream os;
  n.visit([&](auto&& v) { os << v; });
  return os.str();
}

// Collects the dotted keys of all leaves of a table.
void collect_keys(const toml::table& t, const std::string& prefix, std::vector<std::string>& out) {
  for (auto&& [k, v] : t) {
    std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (auto* sub = v.as_table())
      collect_keys(*sub, key, out);
    else
      out.push_back(key);
  }
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

// True when a value of `given` type may replace a default of `expected` type.
bool compatible(const toml::node& expected, const toml::node& given) {
  if (expected.type() == given.type()) {
    if (auto* ea = expected.as_array()) {
      // Arrays: elements must match the default's element type (numbers mix freely).
      const auto* ga = given.as_array();
      if (ea->empty()) return true;
      const toml::node& proto = *ea->get(0);
      for (auto&& el : *ga) {
        bool ok = proto.type() == el.type() ||
                  ((proto.is_floating_point() || proto.is_integer()) &&
                   (el.is_floating_point() || el.is_integer()));
        if (!ok) return false;
      }
    }
    return true;
  }
  return expected.is_floating_point() && given.is_integer();
}

}  // namespace

std::string nearest_key(std::string_view key, const std::vector<std::string>& valid) {
  std::string best;
  std::size_t best_d = static_cast<std::size_t>(-1);
  for (const auto& v : valid) {
    std::size_t d = edit_distance(key, v);
    // Prefer keys that share the last component ("pt.kO" vs "stack.k0").
    if (d < best_d) {
      best_d = d;
      best = v;
    }
  }
  return best;
}

Config Config::from_defaults(std::string_view default_toml) {
  Config c;
  try {
    c.schema_ = toml::parse(default_toml, std::string_view("defaults"));
  } catch (const toml::parse_error& e) {
    throw Error("internal: the default configuration is not valid TOML: " +
                std::string(e.description()));
  }
  c.values_ = c.schema_;
  c.defaults_text_ = std::string(default_toml);
  return c;
}

void Config::merge_file(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) throw Error("--config " + file.string() + ": no such file");
  if (std::filesystem::is_directory(file, ec)) throw Error("--config " + file.string() + ": is a folder, not a TOML file");
  std::ifstream in(file);
  if (!in) throw Error("--config " + file.string() + ": cannot be read");
  std::stringstream ss;
  ss << in.rdbuf();
  merge_text(ss.str(), file.string());
}

void Config::merge_text(std::string_view toml_text, std::string_view origin) {
  toml::table t;
  try {
    t = toml::parse(toml_text, origin);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw Error(std::string(origin) + ":" + std::to_string(b.line) + ":" +
                std::to_string(b.column) + ": " + std::string(e.description()));
  }
  merge_table(t, origin);
}

void Config::merge_table(const toml::table& src, std::string_view origin) {
  std::vector<std::string> given;
  collect_keys(src, "", given);
  const auto valid = keys();
  for (const auto& key : given) {
    auto path = toml::path(key);
    const toml::node* expected = schema_.at_path(path).node();
    if (!expected || expected->is_table()) {
      throw Error("unknown key '" + key + "' in " + std::string(origin) + " (did you mean '" +
                  nearest_key(key, valid) + "'?)");
    }
    const toml::node* value = src.at_path(path).node();
    if (!compatible(*expected, *value)) {
      throw Error("key '" + key + "' in " + std::string(origin) + " must be " +
                  type_name(*expected) + ", got " + type_name(*value) + " (" +
                  node_to_text(*value) + ")");
    }
    // Write into values_: walk/create the parent tables.
    auto parts = split_key(key);
    toml::table* tbl = &values_;
    for (std::size_t i = 0; i + 1 < parts.size(); ++i) tbl = (*tbl)[parts[i]].as_table();
    if (expected->is_floating_point() && value->is_integer())
      tbl->insert_or_assign(parts.back(), static_cast<double>(value->as_integer()->get()));
    else
      value->visit([&](auto&& v) { tbl->insert_or_assign(parts.back(), v); });
  }
}

void Config::set(std::string_view assignment) {
  auto eq = assignment.find('=');
  if (eq == std::string_view::npos || eq == 0)
    throw Error("--set expects KEY=VALUE, got '" + std::string(assignment) + "'");
  std::string key(assignment.substr(0, eq));
  std::string val(assignment.substr(eq + 1));
  // Trim spaces around the key.
  key.erase(0, key.find_first_not_of(' '));
  key.erase(key.find_last_not_of(' ') + 1);
  const std::string origin = "--set " + key;
  std::string text = key + " = " + val;
  try {
    merge_text(text, origin);
  } catch (const Error&) {
    // A bare word (--set aging.kind=log) is taken as a string, if the key wants one.
    const toml::node* expected = schema_.at_path(toml::path(key)).node();
    bool bare_word = !val.empty() && val.find_first_of("\"'[]{}=") == std::string::npos;
    if (expected && expected->is_string() && bare_word) {
      toml::table t;
      auto parts = split_key(key);
      toml::table* tbl = &t;
      for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
        tbl->insert_or_assign(parts[i], toml::table{});
        tbl = (*tbl)[parts[i]].as_table();
      }
      tbl->insert_or_assign(parts.back(), val);
      merge_table(t, origin);
      return;
    }
    throw;
  }
}

const toml::node& Config::node(std::string_view key) const {
  const toml::node* n = values_.at_path(toml::path(key)).node();
  if (!n) throw Error("internal: configuration has no key '" + std::string(key) + "'");
  return *n;
}

bool Config::has(std::string_view key) const {
  return values_.at_path(toml::path(key)).node() != nullptr;
}

double Config::get_double(std::string_view key) const {
  const auto& n = node(key);
  if (auto v = n.value<double>()) return *v;
  throw Error("key '" + std::string(key) + "' must be a number");
}

std::int64_t Config::get_int(std::string_view key) const {
  const auto& n = node(key);
  if (n.is_integer()) return n.as_integer()->get();
  if (n.is_floating_point()) {
    double d = n.as_floating_point()->get();
    if (d == static_cast<double>(static_cast<std::int64_t>(d))) return static_cast<std::int64_t>(d);
  }
  throw Error("key '" + std::string(key) + "' must be an integer");
}

bool Config::get_bool(std::string_view key) const {
  const auto& n = node(key);
  if (n.is_boolean()) return n.as_boolean()->get();
  throw Error("key '" + std::string(key) + "' must be true or false");
}

std::string Config::get_string(std::string_view key) const {
  const auto& n = node(key);
  if (n.is_string()) return n.as_string()->get();
  throw Error("key '" + std::string(key) + "' must be a string");
}

std::vector<double> Config::get_doubles(std::string_view key) const {
  const auto& n = node(key);
  std::vector<double> out;
  if (auto* a = n.as_array()) {
    for (auto&& el : *a) {
      auto v = el.value<double>();
      if (!v) throw Error("key '" + std::string(key) + "' must be an array of numbers");
      out.push_back(*v);
    }
    return out;
  }
  if (auto v = n.value<double>()) return {*v};
  throw Error("key '" + std::string(key) + "' must be an array of numbers");
}

std::vector<std::string> Config::keys() const {
  std::vector<std::string> out;
  collect_keys(schema_, "", out);
  std::sort(out.begin(), out.end());
  return out;
}

nlohmann::json Config::to_json() const {
  std::ostringstream os;
  os << toml::json_formatter{values_};
  return nlohmann::json::parse(os.str());
}

std::string Config::to_toml() const {
  std::ostringstream os;
  os << values_;
  return os.str();
}

}  // namespace core

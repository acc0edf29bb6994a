// core/config.hpp -- TOML configuration with a schema, file merging and --set overrides.
//
// A tool's configuration starts from its embedded default TOML text (every key with its
// default value and a comment that documents it). That text is also the schema: a file or a
// `--set KEY=VALUE` override may only name keys that the defaults have, with a value of the
// same type (an integer is accepted where a float is expected). An unknown key is an error that
// names it and the nearest valid key; a wrong type names the key and the expected type.
//
// Keys are dotted paths matching the TOML sections: `pt.k0`, `aging.kind`, `md.n`.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>
#include <toml++/toml.h>

namespace core {

class Config {
 public:
  //! Parses the defaults (the schema). Throws core::Error if the text is not valid TOML.
  static Config from_defaults(std::string_view default_toml);

  //! Merges a TOML file over the current values (keys and types checked against the schema).
  void merge_file(const std::filesystem::path& file);
  //! Merges TOML text (same checks); `origin` names the source in error messages.
  void merge_text(std::string_view toml_text, std::string_view origin);
  //! Applies one override "a.b=VALUE", VALUE a TOML value (1e-3, "log", log, [1, 2], true).
  //! A bare word that is not a TOML value is taken as a string (--set aging.kind=log).
  void set(std::string_view assignment);

  bool has(std::string_view key) const;
  double get_double(std::string_view key) const;
  std::int64_t get_int(std::string_view key) const;
  bool get_bool(std::string_view key) const;
  std::string get_string(std::string_view key) const;
  std::vector<double> get_doubles(std::string_view key) const;  //!< an array of numbers

  //! All keys of the schema, dotted, sorted.
  std::vector<std::string> keys() const;
  //! The resolved configuration as JSON (for run.json) and as TOML (re-usable as --config).
  nlohmann::json to_json() const;
  std::string to_toml() const;
  //! The documented default text this configuration was built from.
  const std::string& defaults_text() const { return defaults_text_; }

 private:
  void merge_table(const toml::table& src, std::string_view origin);
  const toml::node& node(std::string_view key) const;

  toml::table schema_;
  toml::table values_;
  std::string defaults_text_;
};

//! The valid key nearest to `key` by edit distance (for "did you mean" messages).
std::string nearest_key(std::string_view key, const std::vector<std::string>& valid);

}  // namespace core

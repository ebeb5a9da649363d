#pragma once
// YAML configs read into plain Options structs. The reader remembers which keys were read, so a typo'd
// (unknown) key, a missing key and a value of the wrong type are each an error naming the file and the key.
// `--set dotted.key=value` overrides are applied before reading and checked the same way.
#include <cmath>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "core/error.h"

namespace ddvnb {

class ConfigReader {
 public:
  static ConfigReader FromFile(const std::string& path, const std::vector<std::string>& overrides = {});
  // `source` names the text in messages, as a file name would.
  static ConfigReader FromString(const std::string& yaml, const std::string& source,
                                 const std::vector<std::string>& overrides = {});

  // Required key (dotted paths reach into mappings: "train.epochs").
  template <typename T>
  T Get(const std::string& key) const {
    const YAML::Node node = Find(key);
    if (!node) throw Error(Cat(WhereIs(key), ": missing key '", Qualified(key), "'"));
    return Convert<T>(node, key);
  }
  // Optional key with a default.
  template <typename T>
  T Get(const std::string& key, const T& fallback) const {
    const YAML::Node node = Find(key);
    if (!node || node.IsNull()) {
      MarkUsed(key);
      return fallback;
    }
    return Convert<T>(node, key);
  }
  bool Has(const std::string& key) const;
  // Optional [min, max] list: fills both when present; a list of another length is an Error naming the key.
  void GetRange(const std::string& key, double* min, double* max) const;
  // A reader of the nested mapping under `key` (required), sharing this one's record of used keys.
  ConfigReader Section(const std::string& key) const;
  // The keys of this mapping, in file order.
  std::vector<std::string> Keys() const;

  // Throws for the first key of this (section's) tree that no Get, Has or Section touched.
  void CheckNoUnknownKeys() const;

  // The effective config (file plus overrides), as YAML text; saved beside outputs.
  std::string EffectiveYaml() const;
  void SaveEffective(const std::string& path) const;
  const std::string& source() const;

 private:
  struct State;
  ConfigReader(std::shared_ptr<State> state, std::string prefix);

  YAML::Node Find(const std::string& key) const;
  YAML::Node Here() const;  // this section's mapping
  void MarkUsed(const std::string& key) const;
  std::string Qualified(const std::string& key) const;
  // The file name, with "(--set KEY=VALUE)" when the key came from an override.
  std::string WhereIs(const std::string& key) const;
  [[noreturn]] void ThrowWrongType(const YAML::Node& node, const std::string& key, const char* expected) const;

  template <typename T>
  T Convert(const YAML::Node& node, const std::string& key) const;

  std::shared_ptr<State> state_;
  std::string prefix_;  // "" or "train." for a section
};

// An options struct's numeric fields as a config names them: read, checked and recorded from one list.
template <typename Options>
using ConfigFields = std::vector<std::pair<const char*, double Options::*>>;

// Each field's key in `section` where present; the struct's value stays where not.
template <typename Options>
void GetFields(const ConfigReader& section, const ConfigFields<Options>& fields, Options* options) {
  for (const auto& [key, member] : fields) options->*member = section.Get<double>(key, options->*member);
}

namespace config_detail {
template <typename T> struct TypeName { static constexpr const char* value = "a value of the expected type"; };
template <> struct TypeName<int> { static constexpr const char* value = "an integer"; };
template <> struct TypeName<int64_t> { static constexpr const char* value = "an integer"; };
template <> struct TypeName<double> { static constexpr const char* value = "a number"; };
template <> struct TypeName<bool> { static constexpr const char* value = "true or false"; };
template <> struct TypeName<std::string> { static constexpr const char* value = "a string"; };
template <typename T> struct TypeName<std::vector<T>> { static constexpr const char* value = "a list"; };
}  // namespace config_detail

namespace config_detail {
// One rule for every number: NaN and infinity are no setting (.nan would pass every comparison a Check() makes).
template <typename T> bool IsFinite(const T& value) {
  if constexpr (std::is_floating_point_v<T>) return std::isfinite(value);
  return true;
}
template <typename T> bool IsFinite(const std::vector<T>& values) {
  for (const T& value : values)
    if (!IsFinite(value)) return false;
  return true;
}
}  // namespace config_detail

template <typename T>
T ConfigReader::Convert(const YAML::Node& node, const std::string& key) const {
  MarkUsed(key);
  constexpr bool kScalar = std::is_arithmetic_v<T> || std::is_same_v<T, std::string>;
  if (kScalar && !node.IsScalar()) ThrowWrongType(node, key, config_detail::TypeName<T>::value);
  T value;
  try {
    value = node.as<T>();
  } catch (const YAML::Exception&) {
    ThrowWrongType(node, key, config_detail::TypeName<T>::value);
  }
  if (!config_detail::IsFinite(value)) ThrowWrongType(node, key, "a finite number");
  return value;
}

// Parses YAML text of one document without aliases (refused: their expanded tree can be exponentially large);
// `source` names it in the one-line Error for malformed text.
YAML::Node LoadPlainYaml(const std::string& yaml, const std::string& source);

// Splits "a.b=value" into its key and value; throws naming the argument when it is not of that form.
std::pair<std::string, std::string> ParseOverride(const std::string& assignment);

}  // namespace ddvnb

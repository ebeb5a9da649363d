#include "core/config.h"

#include <functional>
#include <sstream>

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>

#include "core/atomic_file.h"

namespace ddvnb {
namespace {

std::vector<std::string> SplitKey(const std::string& key) {
  std::vector<std::string> parts;
  size_t start = 0;
  while (true) {
    const size_t dot = key.find('.', start);
    parts.push_back(key.substr(start, dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return parts;
}

// Looks `parts` up without creating nodes (const operator[] never inserts).
YAML::Node Lookup(const YAML::Node& node, const std::vector<std::string>& parts, size_t i) {
  if (i == parts.size()) return node;
  if (!node.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  const YAML::Node child = node[parts[i]];
  if (!child) return YAML::Node(YAML::NodeType::Undefined);
  return Lookup(child, parts, i + 1);
}

std::string Describe(const YAML::Node& node) {
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsMap()) return "a mapping";
  if (node.IsSequence()) return "a list";
  return "nothing";
}

// yaml-cpp keeps both entries of a key given twice and lookups see only the first, so a second value (an edit
// appended below the original) would be ignored without a word.
void CheckNoDuplicateKeys(const YAML::Node& node, const std::string& prefix, const std::string& source) {
  if (node.IsSequence())
    for (const YAML::Node& item : node) CheckNoDuplicateKeys(item, prefix, source);
  if (!node.IsMap()) return;
  std::set<std::string> seen;
  for (const auto& entry : node) {
    if (!entry.first.IsScalar())
      throw Error(Cat(source, ":", entry.first.Mark().line + 1, ": a key under '", prefix, "' is not a plain name"));
    const std::string key = prefix + entry.first.Scalar();
    if (!seen.insert(key).second)
      throw Error(Cat(source, ":", entry.first.Mark().line + 1, ": key '", key, "' is given twice"));
    CheckNoDuplicateKeys(entry.second, key + ".", source);
  }
}

// Walks the text's parse events before it is loaded. An alias (*name) makes a tree whose walk grows exponentially
// with its size (a 1 KB "billion laughs" file hangs any reader of the expanded tree), and configs have no use for
// one; a second document would be ignored without a word.
class PlainYamlCheck : public YAML::EventHandler {
 public:
  explicit PlainYamlCheck(const std::string& source) : source_(source) {}
  void OnDocumentStart(const YAML::Mark& mark) override {
    if (++documents_ > 1)
      throw Error(Cat(source_, ":", mark.line + 1, ": holds a second YAML document ('---'); give one"));
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override {
    throw Error(Cat(source_, ":", mark.line + 1, ": YAML aliases (*name) are not accepted; write the value out"));
  }
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}

 private:
  const std::string& source_;
  int documents_ = 0;
};

}  // namespace

YAML::Node LoadPlainYaml(const std::string& yaml, const std::string& source) {
  try {
    std::istringstream in(yaml);
    YAML::Parser parser(in);
    PlainYamlCheck check(source);
    while (parser.HandleNextDocument(check)) {
    }
    return YAML::Load(yaml);
  } catch (const YAML::ParserException& e) {
    throw Error(Cat(source, ":", e.mark.line + 1, ": malformed YAML (", e.msg, ")"));
  }
}

struct ConfigReader::State {
  std::string source;
  YAML::Node root;
  std::set<std::string> used;      // dotted keys read as values (everything under them is known)
  std::set<std::string> sections;  // dotted keys read as sections (their keys are checked one by one)
  std::vector<std::pair<std::string, std::string>> overrides;  // key, assignment as typed
};

std::pair<std::string, std::string> ParseOverride(const std::string& assignment) {
  const size_t eq = assignment.find('=');
  const std::string key = assignment.substr(0, eq);
  if (eq == std::string::npos || key.empty() || key.front() == '.' || key.back() == '.' ||
      key.find("..") != std::string::npos)
    throw Error(Cat("--set ", assignment, ": expected dotted.key=value"));
  return {key, assignment.substr(eq + 1)};
}

ConfigReader ConfigReader::FromFile(const std::string& path, const std::vector<std::string>& overrides) {
  return FromString(ReadFile(path), path, overrides);
}

ConfigReader ConfigReader::FromString(const std::string& yaml, const std::string& source,
                                      const std::vector<std::string>& overrides) {
  auto state = std::make_shared<State>();
  state->source = source;
  state->root = LoadPlainYaml(yaml, source);
  if (state->root.IsNull()) state->root = YAML::Node(YAML::NodeType::Map);
  if (!state->root.IsMap()) throw Error(Cat(source, ": expected a mapping of keys at the top level"));
  CheckNoDuplicateKeys(state->root, "", source);

  for (const std::string& assignment : overrides) {
    const auto [key, text] = ParseOverride(assignment);
    const YAML::Node value = LoadPlainYaml(text, "--set " + assignment);
    // An empty value (or ~) would unset the key, and the default would be used where the user asked for a value.
    if (!value || value.IsNull()) throw Error(Cat("--set ", assignment, ": gives no value; write key=VALUE"));
    const std::vector<std::string> parts = SplitKey(key);
    YAML::Node node = state->root;
    for (size_t i = 0; i + 1 < parts.size(); ++i) {
      if (!node[parts[i]]) node[parts[i]] = YAML::Node(YAML::NodeType::Map);
      YAML::Node child = node[parts[i]];
      if (!child.IsMap()) throw Error(Cat("--set ", assignment, ": '", parts[i], "' is not a mapping in ", source));
      node.reset(child);  // rebind (operator= on a YAML::Node would assign the value)
    }
    node[parts.back()] = value;
    state->overrides.emplace_back(key, assignment);
  }
  return ConfigReader(std::move(state), "");
}

ConfigReader::ConfigReader(std::shared_ptr<State> state, std::string prefix)
    : state_(std::move(state)), prefix_(std::move(prefix)) {}

const std::string& ConfigReader::source() const { return state_->source; }

std::string ConfigReader::Qualified(const std::string& key) const { return prefix_ + key; }

std::string ConfigReader::WhereIs(const std::string& key) const {
  const std::string full = Qualified(key);
  for (auto it = state_->overrides.rbegin(); it != state_->overrides.rend(); ++it)
    if (it->first == full || full.rfind(it->first + ".", 0) == 0 || it->first.rfind(full + ".", 0) == 0)
      return state_->source + " (--set " + it->second + ")";
  return state_->source;
}

YAML::Node ConfigReader::Find(const std::string& key) const {
  return Lookup(state_->root, SplitKey(Qualified(key)), 0);
}

YAML::Node ConfigReader::Here() const {
  return prefix_.empty() ? state_->root : Lookup(state_->root, SplitKey(prefix_.substr(0, prefix_.size() - 1)), 0);
}

void ConfigReader::MarkUsed(const std::string& key) const { state_->used.insert(Qualified(key)); }

bool ConfigReader::Has(const std::string& key) const {
  const YAML::Node node = Find(key);
  return node && !node.IsNull();
}

void ConfigReader::GetRange(const std::string& key, double* min, double* max) const {
  if (!Has(key)) return;
  const std::vector<double> range = Get<std::vector<double>>(key);
  if (range.size() != 2) throw Error(Cat(WhereIs(key), ": key '", Qualified(key), "' must be a list [min, max]"));
  *min = range[0];
  *max = range[1];
}

ConfigReader ConfigReader::Section(const std::string& key) const {
  const YAML::Node node = Find(key);
  if (!node) throw Error(Cat(WhereIs(key), ": missing key '", Qualified(key), "'"));
  if (!node.IsMap()) ThrowWrongType(node, key, "a mapping");
  state_->sections.insert(Qualified(key));
  return ConfigReader(state_, Qualified(key) + ".");
}

std::vector<std::string> ConfigReader::Keys() const {
  std::vector<std::string> keys;
  for (const auto& entry : Here()) keys.push_back(entry.first.as<std::string>());
  return keys;
}

void ConfigReader::ThrowWrongType(const YAML::Node& node, const std::string& key, const char* expected) const {
  throw Error(Cat(WhereIs(key), ": key '", Qualified(key), "' must be ", expected, " (got ", Describe(node), ")"));
}

void ConfigReader::CheckNoUnknownKeys() const {
  // A key read as a value is known with everything under it; a key read as a section has its keys checked.
  const ConfigReader top(state_, "");
  std::function<void(const YAML::Node&, const std::string&)> check = [&](const YAML::Node& node,
                                                                        const std::string& path) {
    for (const auto& entry : node) {
      const std::string key = path + entry.first.as<std::string>();
      if (state_->used.count(key)) continue;
      if (!state_->sections.count(key)) throw Error(Cat(top.WhereIs(key), ": unknown key '", key, "'"));
      check(entry.second, key + ".");
    }
  };
  check(Here(), prefix_);
}

std::string ConfigReader::EffectiveYaml() const {
  YAML::Emitter out;
  out << state_->root;
  return std::string(out.c_str()) + "\n";
}

void ConfigReader::SaveEffective(const std::string& path) const { WriteFileAtomically(path, EffectiveYaml()); }

}  // namespace ddvnb

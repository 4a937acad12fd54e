#include "farmsim/lib/deploy/yaml_value.h"

#include <yaml-cpp/yaml.h>

#include <set>
#include <stdexcept>

namespace farm::sim::deploy {

YamlValue::YamlValue(std::string text) : kind_(Kind::kString), text_(std::move(text)) {}
YamlValue::YamlValue(const char* text) : YamlValue(std::string(text)) {}
YamlValue::YamlValue(int value) : kind_(Kind::kInteger), text_(std::to_string(value)) {}

YamlValue YamlValue::integer(long long value) {
  YamlValue v;
  v.kind_ = Kind::kInteger;
  v.text_ = std::to_string(value);
  return v;
}

YamlValue YamlValue::boolean(bool value) {
  YamlValue v;
  v.kind_ = Kind::kBoolean;
  v.text_ = value ? "true" : "false";
  return v;
}

YamlValue YamlValue::map() {
  YamlValue v;
  v.kind_ = Kind::kMap;
  return v;
}

YamlValue YamlValue::sequence() {
  YamlValue v;
  v.kind_ = Kind::kSequence;
  return v;
}

YamlValue YamlValue::sequence(const std::vector<std::string>& items) {
  YamlValue v = sequence();
  for (const auto& s : items) v.push_back(s);
  return v;
}

YamlValue YamlValue::literal(std::string text) {
  YamlValue v(std::move(text));
  v.literal_ = true;
  return v;
}

YamlValue& YamlValue::operator[](const std::string& key) {
  if (kind_ == Kind::kNull) kind_ = Kind::kMap;
  if (kind_ != Kind::kMap) throw std::logic_error("YamlValue: '" + key + "' on a non-map");
  for (std::size_t i = 0; i < keys_.size(); ++i)
    if (keys_[i] == key) return items_[i];
  keys_.push_back(key);
  items_.emplace_back();
  return items_.back();
}

YamlValue& YamlValue::push_back(YamlValue value) {
  if (kind_ == Kind::kNull) kind_ = Kind::kSequence;
  if (kind_ != Kind::kSequence) throw std::logic_error("YamlValue: push_back on a non-sequence");
  items_.push_back(std::move(value));
  return items_.back();
}

bool plain_scalar_changes_type(const std::string& s) {
  if (s.empty()) return true;
  static const std::set<std::string> words = {
      "~",     "null",  "Null",  "NULL",  "true",  "True", "TRUE", "false", "False", "FALSE",
      "y",     "Y",     "yes",   "Yes",   "YES",   "n",    "N",    "no",    "No",    "NO",
      "on",    "On",    "ON",    "off",   "Off",   "OFF",  ".inf", ".Inf",  ".INF",  "-.inf",
      "-.Inf", "-.INF", "+.inf", "+.Inf", "+.INF", ".nan", ".NaN", ".NAN",  "<<",    "="};
  if (words.count(s)) return true;
  // Numbers of either schema: decimal, float, exponent, hex (0x), octal (0o, 0755), binary (0b),
  // YAML 1.1 sexagesimal (1:30) and digit separators (1_000). A text made only of such
  // characters and starting like a number is quoted; quoting a non-number costs nothing.
  std::size_t i = 0;
  if (s[0] == '-' || s[0] == '+') i = 1;
  if (i < s.size() && s[i] == '.') ++i;
  if (i >= s.size() || s[i] < '0' || s[i] > '9') return false;
  for (char c : s) {
    const bool ok = (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F') ||
                    c == 'x' || c == 'X' || c == 'o' || c == 'O' || c == '_' || c == '.' ||
                    c == ':' || c == '+' || c == '-';
    if (!ok) return false;
  }
  return true;
}

namespace {

// True if `text` emitted as a block literal reads back unchanged.
bool literal_round_trips(const std::string& text) {
  if (text.empty() || text.back() != '\n') return false;
  YAML::Emitter out;
  out << YAML::BeginMap << YAML::Key << "t" << YAML::Value << YAML::Literal << text << YAML::EndMap;
  if (!out.good()) return false;
  try {
    const YAML::Node back = YAML::Load(out.c_str());
    return back["t"] && back["t"].as<std::string>() == text;
  } catch (const YAML::Exception&) {
    return false;
  }
}

void emit_value(YAML::Emitter& out, const YamlValue& v) {
  switch (v.kind()) {
    case YamlValue::Kind::kNull:
      out << YAML::Null;
      return;
    case YamlValue::Kind::kInteger:
    case YamlValue::Kind::kBoolean:
      out << v.text();
      return;
    case YamlValue::Kind::kString:
      if (v.is_literal() && literal_round_trips(v.text())) {
        out << YAML::Literal << v.text();
      } else if (v.is_literal() || plain_scalar_changes_type(v.text())) {
        out << YAML::DoubleQuoted << v.text();
      } else {
        out << v.text();
      }
      return;
    case YamlValue::Kind::kMap:
      if (v.keys().empty()) {
        out << YAML::Flow << YAML::BeginMap << YAML::EndMap;
        return;
      }
      out << YAML::BeginMap;
      for (std::size_t i = 0; i < v.keys().size(); ++i) {
        out << YAML::Key;
        if (plain_scalar_changes_type(v.keys()[i])) out << YAML::DoubleQuoted;
        out << v.keys()[i] << YAML::Value;
        emit_value(out, v.items()[i]);
      }
      out << YAML::EndMap;
      return;
    case YamlValue::Kind::kSequence:
      if (v.items().empty()) {
        out << YAML::Flow << YAML::BeginSeq << YAML::EndSeq;
        return;
      }
      out << YAML::BeginSeq;
      for (const auto& item : v.items()) emit_value(out, item);
      out << YAML::EndSeq;
      return;
  }
}

}  // namespace

std::string emit_yaml(const YamlValue& document) {
  YAML::Emitter out;
  out.SetIndent(2);
  emit_value(out, document);
  if (!out.good()) throw std::runtime_error("YAML emitter: " + out.GetLastError());
  std::string text = out.c_str();
  if (text.empty() || text.back() != '\n') text += '\n';
  return text;
}

std::string emit_yaml_documents(const std::vector<YamlValue>& documents) {
  std::string text;
  for (const auto& d : documents) text += "---\n" + emit_yaml(d);
  return text;
}

}  // namespace farm::sim::deploy

#pragma once
// YamlValue: a YAML document built in code and written with yaml-cpp's emitter, for the
// generated deployment files (deploy.h).
//
// Two properties the generators rely on, which YAML::Node does not give:
//  * a map keeps the order in which its keys were added (a manifest reads top-down: apiVersion,
//    kind, metadata, spec);
//  * a string stays a string: one that a YAML reader would take for a number, a boolean or null
//    ("0", "true", "1e3", "~", "") is written quoted, so a Kubernetes env value "0" or a compose
//    port "7410" reaches the reader as the string it is. Numbers and booleans are their own
//    kinds (YamlValue::integer, YamlValue::boolean).
// A literal (YamlValue::literal) is written as a block scalar (`|`) when that reads back as the
// same text, else double-quoted: either way a reader gets the text byte for byte.
#include <string>
#include <vector>

namespace farm::sim::deploy {

class YamlValue {
 public:
  enum class Kind { kNull, kString, kInteger, kBoolean, kMap, kSequence };

  YamlValue() = default;  // null
  YamlValue(std::string text);
  YamlValue(const char* text);
  YamlValue(int value);

  static YamlValue integer(long long value);
  static YamlValue boolean(bool value);
  static YamlValue map();
  static YamlValue sequence();
  static YamlValue sequence(const std::vector<std::string>& items);
  static YamlValue literal(std::string text);

  Kind kind() const { return kind_; }
  // Map access: the value of `key`, added (null) at the end if absent. Turns a null into a map.
  YamlValue& operator[](const std::string& key);
  // Sequence append; returns the element added. Turns a null into a sequence.
  YamlValue& push_back(YamlValue value);

  const std::string& text() const { return text_; }
  const std::vector<std::string>& keys() const { return keys_; }
  const std::vector<YamlValue>& items() const { return items_; }
  bool is_literal() const { return literal_; }

 private:
  Kind kind_ = Kind::kNull;
  std::string text_;  // kString: the text; kInteger, kBoolean: the plain scalar
  bool literal_ = false;
  std::vector<std::string> keys_;  // kMap: keys, in order
  std::vector<YamlValue> items_;   // kMap: values (same order as keys_); kSequence: items
};

// True if a plain (unquoted) scalar `text` would be read as something other than this string
// (YAML 1.1 and 1.2 core schema: numbers, booleans, null, empty).
bool plain_scalar_changes_type(const std::string& text);

// One document, without a leading "---", ending in a newline.
std::string emit_yaml(const YamlValue& document);
// Several documents, each introduced by "---".
std::string emit_yaml_documents(const std::vector<YamlValue>& documents);

}  // namespace farm::sim::deploy

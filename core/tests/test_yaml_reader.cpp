// The YAML loader's document count: it stands in for YAML::LoadAll, which never returns on some
// inputs (yaml-cpp 0.7, a document holding a stray ','), so it must count what LoadAll counts on
// well-formed streams.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/config/yaml_reader.h"

using farm::core::count_yaml_documents;

TEST(YamlDocuments, CountsImplicitExplicitAndClosedDocuments) {
  EXPECT_EQ(count_yaml_documents(""), 0);
  EXPECT_EQ(count_yaml_documents("# only a comment\n\n   \n"), 0);
  EXPECT_EQ(count_yaml_documents("a: 1\nb: 2\n"), 1);
  EXPECT_EQ(count_yaml_documents("---\na: 1\n"), 1);
  EXPECT_EQ(count_yaml_documents("%YAML 1.2\n---\na: 1\n...\n"), 1);
  EXPECT_EQ(count_yaml_documents("a: 1\n---\nb: 2\n"), 2);
  EXPECT_EQ(count_yaml_documents("a: 1\n---\n"), 2);  // an explicit empty second document
  EXPECT_EQ(count_yaml_documents("a: 1\n...\nb: 2\n"), 2);
  EXPECT_EQ(count_yaml_documents("a: 1\r\n---\r\nb: 2\r\n"), 2);
}

TEST(YamlDocuments, MarkersOnlyCountAtTheStartOfALineAndAlone) {
  // Indented, inside a value, or followed by more characters: content, not a marker.
  EXPECT_EQ(count_yaml_documents("a: |\n  ---\n  text\nb: 1\n"), 1);
  EXPECT_EQ(count_yaml_documents("a: 1\n----\n"), 1);
  EXPECT_EQ(count_yaml_documents("a: '---'\nb: ...x\n"), 1);
}

TEST(YamlDocuments, AStrayCommaLoadsWithoutHangingAndIsRefused) {
  // A regression hangs here, and CTest's timeout fails the test.
  const auto file = std::filesystem::temp_directory_path() / "farm_yaml_stray_comma.yaml";
  std::ofstream(file) << ",\nname: x\n";
  try {
    farm::core::load_yaml_file(file);
    ADD_FAILURE() << "a stray comma before the mapping was loaded";
  } catch (const farm::core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("expected a YAML mapping"), std::string::npos) << e.what();
  }
  std::filesystem::remove(file);
}

// Dotted key paths into a scenario document (io/toml_edit.hpp), the path behind Python's item
// assignment and the Monte Carlo dispersions: tables, and [[canopy]] sections by their names.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "prps/io/toml_edit.hpp"
#include "prps/io/toml_reader.hpp"

namespace prps::io {
namespace {

toml::table cluster_doc() {
  return parse_toml_text(R"(
[payload]
mass_kg = 1.0
[[canopy]]
name = "main1"
[canopy.riser]
stiffness_N_per_m = 1e6
[[canopy]]
name = "main2"
[canopy.riser]
stiffness_N_per_m = 2e6
)",
                         "<doc>");
}

ValueHolder number(double v) {
  ValueHolder h;
  h.push_back(v);
  return h;
}

TEST(TomlEdit, CanopySectionsAreAddressedByName) {
  toml::table doc = cluster_doc();
  const toml::node* k2 = find_key_path(doc, "canopy.main2.riser.stiffness_N_per_m");
  ASSERT_NE(k2, nullptr);
  EXPECT_EQ(k2->value<double>(), 2e6);
  apply_edit(doc, "canopy.main1.riser.stiffness_N_per_m", number(5e5), "<doc>");
  EXPECT_EQ(find_key_path(doc, "canopy.main1.riser.stiffness_N_per_m")->value<double>(), 5e5);
  EXPECT_EQ(find_key_path(doc, "canopy.main2.riser.stiffness_N_per_m")->value<double>(), 2e6);
  std::vector<std::string> paths;
  collect_key_paths(doc, "", paths);
  EXPECT_NE(std::find(paths.begin(), paths.end(), "canopy.main2.riser.stiffness_N_per_m"),
            paths.end());
  EXPECT_EQ(find_key_path(doc, "canopy.main3.riser.stiffness_N_per_m"), nullptr);
}

TEST(TomlEdit, AKeyOfACanopyThatDoesNotExistNamesTheCanopies) {
  toml::table doc = cluster_doc();
  try {
    apply_edit(doc, "canopy.main5.inflation.reef_ratio", number(0.4), "campaign.toml");
    FAIL() << "expected a ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("campaign.toml"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("no [[canopy]] named 'main5'"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("main1, main2"));
  }
  EXPECT_THROW(apply_edit(doc, "canopy.riser", number(1.0), "campaign.toml"), ScenarioError);
}

// A canopy's inflation stages (inline tables without names) by their 0-based index, as the
// events name them (stage1_start): the Monte Carlo dispersions of reef-cutter times.
TEST(TomlEdit, InflationStagesAreAddressedByIndex) {
  toml::table doc = parse_toml_text(R"(
[[canopy]]
name = "main1"
[canopy.inflation]
stages = [{ratio = 0.06, fill_time_s = 1.0}, {ratio = 0.2, start_s = 10.0, fill_time_s = 1.5}]
)",
                                    "<doc>");
  const std::string key = "canopy.main1.inflation.stages.1.start_s";
  ASSERT_NE(find_key_path(doc, key), nullptr);
  EXPECT_EQ(find_key_path(doc, key)->value<double>(), 10.0);
  apply_edit(doc, key, number(10.4), "<doc>");
  EXPECT_EQ(find_key_path(doc, key)->value<double>(), 10.4);
  EXPECT_EQ(find_key_path(doc, "canopy.main1.inflation.stages.0.ratio")->value<double>(), 0.06);
  std::vector<std::string> paths;
  collect_key_paths(doc, "", paths);
  EXPECT_NE(std::find(paths.begin(), paths.end(), key), paths.end());
  EXPECT_EQ(find_key_path(doc, "canopy.main1.inflation.stages.2.ratio"), nullptr);
  try {
    apply_edit(doc, "canopy.main1.inflation.stages.7.start_s", number(1.0), "campaign.toml");
    FAIL() << "expected a ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("(there are: 0, 1)"));
  }
}

}  // namespace
}  // namespace prps::io

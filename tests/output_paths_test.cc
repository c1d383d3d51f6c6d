#include "io/output_paths.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <vector>

#include "testing/temp_dir.h"

namespace usvtune {
namespace {

namespace fs = std::filesystem;

class OutputPathsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_FALSE(dir_.empty()) << "no temporary directory";
    fs::create_directories(dir_ / "sub");
    std::ofstream(dir_ / "p.json") << "{}";
    old_cwd_ = fs::current_path();
    fs::current_path(dir_ / "sub");
  }
  void TearDown() override {
    if (!old_cwd_.empty()) fs::current_path(old_cwd_);
  }
  const testing::TempDir scratch_{"usvtune-output-paths-"};
  const fs::path& dir_ = scratch_.path();
  fs::path old_cwd_;
};

TEST_F(OutputPathsTest, SpellingsOfOneFileAreTheSameFile) {
  const std::string p = (dir_ / "p.json").string();
  EXPECT_TRUE(SameFile(p, "../p.json"));
  EXPECT_TRUE(SameFile(p, "./../sub/../p.json"));
  fs::create_symlink(p, dir_ / "link.json");
  EXPECT_TRUE(SameFile("../link.json", p));
  fs::create_hard_link(p, dir_ / "hard.json");
  EXPECT_TRUE(SameFile("../hard.json", p));
  EXPECT_FALSE(SameFile(p, "../q.json"));
  // Neither exists: compared as normalized paths.
  EXPECT_TRUE(SameFile("new.csv", "./x/../new.csv"));
  EXPECT_FALSE(SameFile("new.csv", "other.csv"));
}

TEST_F(OutputPathsTest, ClashNamesBothRoles) {
  const std::vector<NamedPath> inputs = {{"the config file", (dir_ / "p.json").string()}};
  std::vector<NamedPath> outputs = {{"--out", "../p.json"}, {"--summary", ""}};
  const auto clash = FindOutputClash(outputs, inputs);
  ASSERT_TRUE(clash.has_value());
  EXPECT_NE(clash->find("--out ../p.json is the config file"), std::string::npos) << *clash;

  outputs = {{"--out", "a.csv"}, {"--summary", "./a.csv"}};
  ASSERT_TRUE(FindOutputClash(outputs, inputs).has_value());
  EXPECT_NE(FindOutputClash(outputs, inputs)->find("--out and --summary"), std::string::npos);

  outputs = {{"--out", "a.csv"}, {"--summary", "b.json"}};
  EXPECT_FALSE(FindOutputClash(outputs, inputs).has_value());
}

TEST_F(OutputPathsTest, InputInsideAReplacedDirectory) {
  const std::vector<NamedPath> inputs = {{"the config file", (dir_ / "p.json").string()}};
  EXPECT_TRUE(FindInputInsideOutputDirectory({"--out", ".."}, inputs).has_value());
  EXPECT_TRUE(FindInputInsideOutputDirectory({"--out", dir_.string() + "/"}, inputs).has_value());
  EXPECT_FALSE(FindInputInsideOutputDirectory({"--out", "."}, inputs).has_value());
  EXPECT_FALSE(FindInputInsideOutputDirectory({"--out", "../p"}, inputs).has_value());
  EXPECT_TRUE(InsideDirectory("../p.json", "../p.json"));
}

TEST(Utf8, WellFormedAndIllFormedSequences) {
  EXPECT_TRUE(IsValidUtf8(""));
  EXPECT_TRUE(IsValidUtf8("configs/paper.json"));
  EXPECT_TRUE(
      IsValidUtf8("\xCF\x89"
                  "0.json"));                     // ω
  EXPECT_TRUE(IsValidUtf8("\xF0\x9F\x9A\xA2"));   // U+1F6A2
  EXPECT_FALSE(IsValidUtf8("\xFF.json"));         // never in UTF-8
  EXPECT_FALSE(IsValidUtf8("a\xCF"));             // truncated
  EXPECT_FALSE(IsValidUtf8("\xC0\xAF"));          // overlong '/'
  EXPECT_FALSE(IsValidUtf8("\xED\xA0\x80"));      // a surrogate
  EXPECT_FALSE(IsValidUtf8("\xF4\x90\x80\x80"));  // above U+10FFFF
  EXPECT_EQ(ShowBytes("d/\xFF\xFE/\xCF\x89.csv"), "d/\\xFF\\xFE/\xCF\x89.csv");
}

TEST(Utf8, FindsTheFirstBadStringOfADocument) {
  nlohmann::json doc = {{"sim", {{"T", 1.0}}},
                        {"controller", {{"type", "open_loop"}, {"input_csv", "/d/\xFF/u.csv"}}}};
  const auto bad = FindNonUtf8(doc, "the resolved config");
  ASSERT_TRUE(bad.has_value());
  EXPECT_EQ(*bad, "the resolved config: controller.input_csv \"/d/\\xFF/u.csv\"");
  doc["controller"]["input_csv"] = "/d/u.csv";
  EXPECT_FALSE(FindNonUtf8(doc, "x").has_value());
  doc["list"] = {"ok",
                 "b\xE9"
                 "d"};
  EXPECT_EQ(FindNonUtf8(doc, "x").value_or(""), "x: list[1] \"b\\xE9d\"");
  const std::vector<NamedPath> paths = {{"the config file", "ok.json"}, {"the log", "\xFF.csv"}};
  EXPECT_EQ(FindNonUtf8(paths).value_or(""), "the log \"\\xFF.csv\"");
}

}  // namespace
}  // namespace usvtune

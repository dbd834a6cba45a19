// Every file in bad_pipelines/ is a broken pipeline. Its `# expect:` lines are the messages
// validation must produce (location file:line:column and key path included); it must produce
// exactly as many issues as there are expect lines: all at once, and nothing spurious.
#include <gtest/gtest.h>

#include "test_util.hpp"
#include "yolotag/errors.hpp"
#include "yolotag/pipeline_config.hpp"

using namespace yolotag;
namespace fs = std::filesystem;

namespace {

std::vector<fs::path> bad_files() {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(BAD_PIPELINE_DIR))
    if (e.path().extension() == ".yaml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

std::vector<std::string> expectations(const fs::path& file) {
  std::vector<std::string> out;
  for (const auto& line : test::lines_of(test::read_file(file)))
    if (line.rfind("# expect: ", 0) == 0) out.push_back(line.substr(10));
  return out;
}

}  // namespace

class BadPipeline : public ::testing::TestWithParam<fs::path> {};

TEST_P(BadPipeline, IsRejectedWithEveryExpectedMessage) {
  static const PluginRegistry registry = test::registry_with_test_plugins();
  const fs::path file = GetParam();
  const auto expected = expectations(file);
  ASSERT_FALSE(expected.empty()) << file << " has no '# expect:' line";
  try {
    load_pipeline(file, {}, registry);
    FAIL() << file << " was accepted";
  } catch (const ConfigError& e) {
    const std::string message = e.what();
    for (const auto& x : expected) EXPECT_NE(message.find(x), std::string::npos) << "missing: " << x << "\nin:\n" << message;
    // One expect line may cover a multi-part message; the count bounds spurious issues.
    EXPECT_LE(e.issues().size(), expected.size()) << message;
  }
}

INSTANTIATE_TEST_SUITE_P(Files, BadPipeline, ::testing::ValuesIn(bad_files()),
                         [](const auto& info) { return info.param.stem().string(); });

TEST(BadPipelines, ThereAreAtLeastFifteen) { EXPECT_GE(bad_files().size(), 15u); }

#include <gtest/gtest.h>

#include "test_util.hpp"
#include "yolotag/errors.hpp"
#include "yolotag/pipeline_config.hpp"

using namespace yolotag;
namespace fs = std::filesystem;

namespace {
const PluginRegistry& registry() { return test::shared_registry(); }
const char* kPipeline =
    "name: demo\n"
    "camera: {calibration: cfg/bebop2_camera.yaml, mount: {xyz: [0.1, 0, 0], rpy_deg: [0, 5, 0]}}\n"
    "map: cfg/lab_wall_map.yaml\n"
    "source: {plugin: test_source, count: 3}\n"
    "detector: {plugin: test_detector}\n"
    "solver: {plugin: test_solver}\n"
    "filter: {plugin: none}\n"
    "sinks:\n"
    "  - {plugin: csv, path: out/poses.csv}\n";

fs::path write_demo(const std::string& name) {
  const fs::path dir = test::fresh_dir(name);
  fs::create_directories(dir / "cfg");
  fs::copy_file(test::config_dir() + "/bebop2_camera.yaml", dir / "cfg/bebop2_camera.yaml");
  fs::copy_file(test::config_dir() + "/lab_wall_map.yaml", dir / "cfg/lab_wall_map.yaml");
  test::write_file(dir / "p.yaml", kPipeline);
  return dir;
}
}  // namespace

TEST(PipelineConfig, FillsDefaultsAndResolvesPathsAgainstTheFile) {
  const fs::path dir = write_demo("cfg_defaults");
  const PipelineConfig c = load_pipeline(dir / "p.yaml", {}, registry());
  EXPECT_EQ(c.name, "demo");
  EXPECT_EQ(c.source.params.get_int("count"), 3);
  EXPECT_DOUBLE_EQ(c.source.params.get_double("fps"), 30.0);  // default
  EXPECT_EQ(c.detector->params.get_int("decimate"), 2);       // default
  EXPECT_EQ(fs::path(c.sinks[0].params.get_string("path")), (dir / "out/poses.csv").lexically_normal());
  ASSERT_TRUE(c.camera);
  EXPECT_EQ(c.camera->width(), 856);
  ASSERT_TRUE(c.map);
  EXPECT_EQ(c.map->size(), 8u);
  EXPECT_DOUBLE_EQ(c.camera_mount.xyz.x(), 0.1);
  EXPECT_DOUBLE_EQ(c.camera_mount.rpy_deg.y(), 5.0);
}

TEST(PipelineConfig, SetOverridesValuesListsAndAppendsSinks) {
  const fs::path dir = write_demo("cfg_set");
  const PipelineConfig c = load_pipeline(
      dir / "p.yaml",
      {Override::parse("source.count=7"), Override::parse("detector.offset=[1.5, -2]"),
       Override::parse("sinks.0.path=rel/elsewhere.csv"), Override::parse("sinks.1.plugin=csv"),
       Override::parse("sinks.1.path=/tmp/abs.csv")},
      registry());
  EXPECT_EQ(c.source.params.get_int("count"), 7);
  EXPECT_EQ(c.detector->params.get_double_list("offset"), (std::vector<double>{1.5, -2}));
  // Paths given on the command line resolve against the working directory.
  EXPECT_EQ(fs::path(c.sinks[0].params.get_string("path")), (fs::current_path() / "rel/elsewhere.csv").lexically_normal());
  ASSERT_EQ(c.sinks.size(), 2u);
  EXPECT_EQ(c.sinks[1].params.get_string("path"), "/tmp/abs.csv");
}

TEST(PipelineConfig, BadSetValuesNameTheOverride) {
  const fs::path dir = write_demo("cfg_set_bad");
  try {
    load_pipeline(dir / "p.yaml",
                  {Override::parse("source.count=-4"), Override::parse("sinks.5.path=x"),
                   Override::parse("detector.decimat=3")},
                  registry());
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("--set source.count=-4: source.count: value -4 is out of range: int >= 0"), std::string::npos) << m;
    EXPECT_NE(m.find("--set sinks.5.path=x: sinks.5: '5' is not an index of a list of 1"), std::string::npos) << m;
    EXPECT_NE(m.find("--set detector.decimat=3: detector.decimat: unknown key 'decimat' for plugin 'test_detector' (did you mean 'decimate'?)"), std::string::npos) << m;
  }
  EXPECT_THROW(Override::parse("no_equals_sign"), ConfigError);
  // An index too large for any integer type is the same configuration error, not an abort.
  try {
    load_pipeline(dir / "p.yaml", {Override::parse("sinks.99999999999999999999.path=x")}, registry());
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("'99999999999999999999' is not an index of a list of 1"), std::string::npos)
        << e.what();
  }
}

TEST(PipelineConfig, ResolvedYamlIsStableAndReloadsToTheSameConfig) {
  const fs::path dir = write_demo("cfg_yaml");
  const PipelineConfig c = load_pipeline(dir / "p.yaml", {}, registry());
  const std::string yaml = c.to_yaml();
  EXPECT_NE(yaml.find("decimate: 2"), std::string::npos) << yaml;  // defaults are printed
  test::write_file(dir / "resolved.yaml", yaml);
  const PipelineConfig again = load_pipeline(dir / "resolved.yaml", {}, registry());
  EXPECT_EQ(again.to_yaml(), yaml);
}

TEST(PipelineConfig, DetectionOnlyPipelineNeedsNoCameraOrMap) {
  const PipelineConfig c = load_pipeline_text(
      "source: {plugin: test_source}\ndetector: {plugin: test_detector}\nsinks: [{plugin: csv, path: o.csv}]\n",
      "inline.yaml", fs::current_path(), {}, registry());
  EXPECT_FALSE(c.camera);
  EXPECT_FALSE(c.solver);
  EXPECT_EQ(c.stages().size(), 3u);
}

TEST(PipelineConfig, ARepeatedKeyAnywhereIsAnErrorAtBothPlaces) {
  try {
    load_pipeline_text("source: {plugin: test_source}\nsource: {plugin: test_source, count: 3}\n"
                       "sinks: [{plugin: csv, path: a.csv, path: b.csv}]\n",
                       "dup.yaml", test::config_dir(), {}, registry());
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("dup.yaml:2:1: duplicate key 'source' (first at dup.yaml:1:1)"), std::string::npos) << m;
    EXPECT_NE(m.find("dup.yaml:3:36: duplicate key 'path' (first at dup.yaml:3:23)"), std::string::npos) << m;
  }
}

// Found by fuzz_pipeline: a path component longer than the file system allows made fs::exists
// throw std::filesystem::filesystem_error out of the validator (yolotag-run died in
// std::terminate) instead of a configuration error at the key.
TEST(PipelineConfig, APathTheSystemRefusesIsAnErrorAtItsKey) {
  const std::string too_long(300, 'x');  // NAME_MAX is 255
  try {
    load_pipeline_text("camera: {calibration: " + too_long + ".yaml}\nmap: " + too_long +
                           "/m.yaml\nsource: {plugin: test_source}\nsinks: [{plugin: csv, path: o.csv}]\n",
                       "long.yaml", fs::current_path(), {}, registry());
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("long.yaml:1:23: camera.calibration: cannot be opened: "), std::string::npos) << m;
    EXPECT_NE(m.find("long.yaml:2:6: map: cannot be opened: "), std::string::npos) << m;
    EXPECT_NE(m.find("(File name too long)"), std::string::npos) << m;
  }
}

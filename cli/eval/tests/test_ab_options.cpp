// yolotag-ab's command line: variants and the configurations they make.

#include <gtest/gtest.h>

#include <fstream>

#include "ab_options.hpp"

using namespace yolotag::eval;

TEST(AbOptions, VariantParsing) {
  const Variant v = parse_variant("fast:detector.decimate=2,filter.cutoff_hz=3.5");
  EXPECT_EQ(v.name, "fast");
  ASSERT_EQ(v.sets.size(), 2u);
  EXPECT_EQ(v.sets[0], "detector.decimate=2");
  EXPECT_EQ(v.sets[1], "filter.cutoff_hz=3.5");
  // Commas inside a YAML list stay with the value.
  const Variant l = parse_variant("mount:camera.mount.xyz=[0.1, 0, 0.02],source.seed=3");
  ASSERT_EQ(l.sets.size(), 2u);
  EXPECT_EQ(l.sets[0], "camera.mount.xyz=[0.1, 0, 0.02]");
  EXPECT_TRUE(parse_variant("baseline:").sets.empty());
  EXPECT_THROW(parse_variant("nocolon"), UsageError);
  EXPECT_THROW(parse_variant(":a=1"), UsageError);
  EXPECT_THROW(parse_variant("x:a=1,b"), UsageError);
}

TEST(AbOptions, ConfigurationsFromPipelinesAndVariants) {
  const std::string dir = ::testing::TempDir();
  for (const char* f : {"a.yaml", "b.yaml"}) std::ofstream(dir + "/" + f) << "source: {plugin: sim}\n";
  AbOptions o = parse_ab_args({dir + "/a.yaml", dir + "/b.yaml", "--repeat", "3", "--align", "se2", "--runner", "/bin/true"});
  EXPECT_EQ(o.repeat, 3);
  EXPECT_EQ(o.eval.align, AlignMode::kSe2);
  auto c = make_configurations(o);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0].name, "a");
  EXPECT_EQ(c[1].name, "b");

  o = parse_ab_args({dir + "/a.yaml", "--variant", "x:filter.plugin=none", "--variant", "y:", "--runner", "/bin/true"});
  c = make_configurations(o);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0].name, "x");
  EXPECT_EQ(c[0].sets, std::vector<std::string>{"filter.plugin=none"});

  o = parse_ab_args({dir + "/a.yaml", dir + "/b.yaml", "--variant", "x:", "--variant", "y w:", "--runner", "/bin/true"});
  c = make_configurations(o);
  ASSERT_EQ(c.size(), 4u);
  EXPECT_EQ(c[3].name, "b/y w");
  EXPECT_EQ(c[3].slug, "b_y_w");
}

TEST(AbOptions, BadArguments) {
  const std::string dir = ::testing::TempDir();
  std::ofstream(dir + "/a.yaml") << "source: {plugin: sim}\n";
  EXPECT_THROW(parse_ab_args({}), UsageError);
  EXPECT_THROW(parse_ab_args({dir + "/missing.yaml"}), UsageError);
  EXPECT_THROW(parse_ab_args({dir + "/a.yaml", "--repeat", "0"}), UsageError);
  EXPECT_THROW(parse_ab_args({dir + "/a.yaml", "--repeat"}), UsageError);
  EXPECT_THROW(parse_ab_args({dir + "/a.yaml", "--align", "affine"}), UsageError);
  EXPECT_THROW(parse_ab_args({dir + "/a.yaml", "--bogus"}), UsageError);
  EXPECT_THROW(parse_ab_args({dir + "/a.yaml", "--variant", "x:", "--variant", "x:a=1"}), UsageError);
  EXPECT_THROW(parse_ab_args({dir + "/a.yaml", "--set", "noequals"}), UsageError);
}

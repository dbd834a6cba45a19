// What yolotag-ab makes of its runs: per-frame pairing across configurations, summaries, the
// table and the CSV, on runs scored from synthetic flights.

#include <gtest/gtest.h>

#include "ab_report.hpp"
#include "test_util.hpp"
#include "yolotag_eval/errors.hpp"

using namespace yolotag::eval;

namespace {

RunRecord scored_run(int seed, double offset, unsigned noise_seed, double gt_shift = 0.0) {
  Trajectory gt = synth::eight(300);
  for (auto& s : gt.samples) s.position.x() += gt_shift;
  Trajectory est = synth::eight(300, 0.0, 0.01, noise_seed);
  for (auto& s : est.samples) s.position.x() += offset + gt_shift;
  RunRecord r;
  r.seed = seed;
  r.ok = true;
  r.stats.fps = 30.0 + seed;
  r.eval = evaluate(est, gt, {});
  return r;
}

ConfigRecord config(const std::string& name, std::vector<RunRecord> runs) {
  ConfigRecord c;
  c.config.name = name;
  c.config.slug = name;
  c.runs = std::move(runs);
  return c;
}

}  // namespace

TEST(AbReport, PairsFramesBySeedAndTime) {
  const ConfigRecord a = config("a", {scored_run(1, 0.0, 1), scored_run(2, 0.0, 2)});
  const ConfigRecord b = config("b", {scored_run(2, 0.05, 3), scored_run(1, 0.05, 4)});
  const auto series = paired_errors(a, b);
  ASSERT_EQ(series.size(), 2u);
  EXPECT_EQ(series[0].a.size(), 300u);
  // Seed 1 of `a` is paired with seed 1 of `b` (listed second).
  EXPECT_DOUBLE_EQ(series[0].b[17], b.runs[1].eval->error_3d[17]);
  const BootstrapResult r = paired_block_bootstrap(series);
  EXPECT_TRUE(r.significant);  // 5 cm offset on 1 cm noise
  EXPECT_GT(r.diff, 0.0);
}

TEST(AbReport, DifferentInputsAreNotCompared) {
  const ConfigRecord a = config("a", {scored_run(1, 0.0, 1)});
  const ConfigRecord b = config("b", {scored_run(1, 0.0, 2, /*gt_shift=*/0.5)});
  try {
    paired_errors(a, b);
    FAIL() << "no error";
  } catch (const EvalError& e) {
    EXPECT_NE(std::string(e.what()).find("different inputs"), std::string::npos) << e.what();
  }
}

TEST(AbReport, SummariesTableAndCsv) {
  std::vector<ConfigRecord> configs{config("a", {scored_run(1, 0.0, 1), scored_run(2, 0.0, 2)}),
                                    config("b", {scored_run(1, 0.05, 3), scored_run(2, 0.05, 4)})};
  RunRecord failed;
  failed.seed = 3;
  failed.error = "yolotag-run exited with 1";
  configs[1].runs.push_back(failed);
  const MeanStd fps = summarize(configs[0], "fps");
  EXPECT_DOUBLE_EQ(fps.mean, 31.5);
  EXPECT_NEAR(fps.std, std::sqrt(0.5), 1e-12);
  EXPECT_EQ(summarize(configs[1], "ate_rmse_3d").n, 2u);  // the failed run has no metrics
  Comparison cmp;
  cmp.status = "ok";
  cmp.ate_3d = paired_block_bootstrap(paired_errors(configs[0], configs[1]));
  configs[1].vs_reference = cmp;
  AbOptions o;
  o.repeat = 3;
  const std::string md = markdown_table(configs, o);
  EXPECT_NE(md.find("| a | 2/2 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| b | 2/3 |"), std::string::npos) << md;
  EXPECT_NE(md.find("**significant**"), std::string::npos) << md;
  EXPECT_NE(md.find(" ± "), std::string::npos);
  const std::string csv = results_csv(configs);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 6);  // header + 5 runs
  EXPECT_NE(csv.find("\nb,3,0,"), std::string::npos) << csv;
  const std::string json = results_json(configs, o, "", {});
  EXPECT_NE(json.find("\"reference\": \"a\""), std::string::npos);
  EXPECT_NE(json.find("\"error\": \"yolotag-run exited with 1\""), std::string::npos);
}

// yolotag-paired: is configuration B's per-frame error different from A's? The paired
// moving-block bootstrap of yolotag-ab (bootstrap.hpp) for errors computed elsewhere, e.g. the
// closed-loop tracking errors of pipelines/closed_loop/make_table1_closed_loop.py, whose flights
// are not yolotag-ab runs.

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "yolotag_eval/bootstrap.hpp"
#include "yolotag_eval/errors.hpp"
#include "yolotag_eval/json_writer.hpp"

using namespace yolotag::eval;

namespace {

const char* const kUsage =
    "usage: yolotag-paired --a A.txt --b B.txt [--a A2.txt --b B2.txt ...] [--block N] [--resamples N]\n"
    "Each file holds one configuration's per-frame errors of one run (one number per line,\n"
    "'#' lines skipped); the k-th --a and the k-th --b are the same run of two configurations\n"
    "and must have the same number of values (pairs: line i of A with line i of B). Prints one\n"
    "JSON object: n, rmse_a, rmse_b, diff (rmse_b - rmse_a), ci_low, ci_high (95 %), p_value,\n"
    "significant, blocks, block (the paired moving-block bootstrap, docs/evaluation.md).\n"
    "Exit status: 0 success, 2 bad arguments or input.\n";

std::vector<double> read_errors(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw EvalError(path + ": cannot open");
  std::vector<double> values;
  std::string line;
  for (std::size_t n = 1; std::getline(in, line); ++n) {
    if (line.empty() || line[0] == '#') continue;
    char* end = nullptr;
    const double v = std::strtod(line.c_str(), &end);
    while (*end == ' ' || *end == '\t' || *end == '\r') ++end;
    if (end == line.c_str() || *end != '\0' || !std::isfinite(v) || v < 0)
      throw EvalError(path + ":" + std::to_string(n) + ": not an error value (a finite number >= 0): '" + line + "'");
    values.push_back(v);
  }
  if (values.empty()) throw EvalError(path + ": no values");
  return values;
}

std::size_t parse_count(const std::string& flag, const std::string& v) {
  char* end = nullptr;
  const long long x = std::strtoll(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || x < 0 || x > 100000000)
    throw EvalError(flag + " needs a whole number in [0, 1e8], not '" + v + "'");
  return static_cast<std::size_t>(x);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    std::vector<std::string> a_files, b_files;
    BootstrapOptions options;
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      if (arg == "-h" || arg == "--help") {
        std::cout << kUsage;
        return 0;
      }
      if (i + 1 >= argc) throw EvalError(arg + ": needs a value (or unknown argument)");
      const std::string value = argv[++i];
      if (arg == "--a") a_files.push_back(value);
      else if (arg == "--b") b_files.push_back(value);
      else if (arg == "--block") options.block = parse_count(arg, value);
      else if (arg == "--resamples") options.resamples = parse_count(arg, value);
      else throw EvalError("unknown argument " + arg);
    }
    if (a_files.empty() || a_files.size() != b_files.size())
      throw EvalError("give as many --a as --b files, at least one of each (" + std::to_string(a_files.size()) +
                      " --a, " + std::to_string(b_files.size()) + " --b)");
    if (options.resamples < 100) throw EvalError("--resamples must be at least 100");
    std::vector<PairedSeries> series;
    for (std::size_t k = 0; k < a_files.size(); ++k) {
      PairedSeries s{read_errors(a_files[k]), read_errors(b_files[k])};
      if (s.a.size() != s.b.size())
        throw EvalError(a_files[k] + " has " + std::to_string(s.a.size()) + " values, " + b_files[k] + " has " +
                        std::to_string(s.b.size()) + ": a pair needs the same frames");
      series.push_back(std::move(s));
    }
    const BootstrapResult r = paired_block_bootstrap(series, options);
    JsonWriter w(0);
    w.begin_object()
        .field("n", r.n)
        .field("rmse_a", r.rmse_a)
        .field("rmse_b", r.rmse_b)
        .field("diff", r.diff)
        .field("ci_low", r.ci_low)
        .field("ci_high", r.ci_high)
        .field("p_value", r.p_value)
        .field("significant", r.significant)
        .field("blocks", r.blocks)
        .field("block", r.block)
        .end_object();
    std::cout << w.str() << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "yolotag-paired: " << e.what() << "\n";
    return 2;
  }
}

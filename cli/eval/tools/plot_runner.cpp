#include "plot_runner.hpp"

#include <cstdlib>
#include <iostream>

#include "subprocess.hpp"
#include "yolotag_eval/errors.hpp"

namespace yolotag::eval {

std::filesystem::path plots_dir() {
  if (const char* env = std::getenv("YOLOTAG_PLOTS_DIR"); env && *env) return env;
  return executable_dir().parent_path() / "share" / "yolotag" / "plots";
}

std::string python_interpreter() {
  if (const char* env = std::getenv("YOLOTAG_PYTHON"); env && *env) return env;
  return "/usr/bin/python3";
}

bool run_plot_script(const std::string& script, const std::vector<std::string>& args,
                     const std::filesystem::path& log) {
  const auto path = plots_dir() / script;
  if (!std::filesystem::exists(path)) {
    std::cerr << "warning: plotting script " << path << " not found (set YOLOTAG_PLOTS_DIR); no plots\n";
    return false;
  }
  std::vector<std::string> argv{python_interpreter(), path.string()};
  argv.insert(argv.end(), args.begin(), args.end());
  int rc;
  try {
    rc = run_process(argv, log);
  } catch (const EvalError& e) {
    std::cerr << "warning: " << e.what() << "; no plots\n";
    return false;
  }
  if (rc != 0) {
    std::cerr << "warning: plotting failed (exit " << rc << "): " << shell_quote(argv) << "\n"
              << tail_of_file(log) << "  full log: " << log.string() << "\n";
    return false;
  }
  return true;
}

}  // namespace yolotag::eval

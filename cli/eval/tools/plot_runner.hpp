#pragma once
// Calling the matplotlib scripts (cli/eval/plots/) through Debian's python3. They are
// installed in <prefix>/share/yolotag/plots next to the tools' bin/ folder; the environment
// can point elsewhere: YOLOTAG_PLOTS_DIR (the scripts), YOLOTAG_PYTHON (the interpreter,
// default /usr/bin/python3, which has numpy, scipy and matplotlib on Debian).

#include <filesystem>
#include <string>
#include <vector>

namespace yolotag::eval {

std::filesystem::path plots_dir();
std::string python_interpreter();

// Runs `script` (a file name inside plots_dir()) with `args`; the script's output goes to
// `log`. Returns true on success; false (with a line on stderr naming the log) otherwise.
// Plots never fail a run: the numbers are the result, the pictures are a view of them.
bool run_plot_script(const std::string& script, const std::vector<std::string>& args,
                     const std::filesystem::path& log);

}  // namespace yolotag::eval

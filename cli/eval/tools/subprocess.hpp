#pragma once
// Running another program and waiting for it: the A/B tool runs yolotag-run, both tools run
// the plotting scripts. No shell is involved, so arguments need no quoting.

#include <filesystem>
#include <string>
#include <vector>

namespace yolotag::eval {

// Runs argv[0] (looked up on PATH when it has no '/') with stdout and stderr appended to
// `log` (empty: inherited). Returns the exit status; 128 + signal when killed by a signal.
// Throws EvalError when the program cannot be started at all.
int run_process(const std::vector<std::string>& argv, const std::filesystem::path& log = {});

// Same, capturing stdout into `out` (stderr inherited or appended to `log`).
int run_process_capture(const std::vector<std::string>& argv, std::string& out,
                        const std::filesystem::path& log = {});

// The folder of the running executable (/proc/self/exe).
std::filesystem::path executable_dir();

// The last `max_lines` lines of a text file ("" when unreadable), for error messages.
std::string tail_of_file(const std::filesystem::path& path, std::size_t max_lines = 15);

// "a b 'c d'": a command line for messages, quoted the way a shell would need it.
std::string shell_quote(const std::vector<std::string>& argv);

}  // namespace yolotag::eval

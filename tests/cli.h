// Running the vkshade command line from a test: exit code, standard output
// and error, with the files in a scratch folder of this test process.
#pragma once

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

namespace vkshade::test {

struct CliRun {
    int code = -1; // exit status, -1 when killed by a signal
    std::string out, err;
    double seconds = 0.0; // wall time of the run
};

// temp/vkshade-TAG-PID, created.
inline std::filesystem::path scratchDir(const std::string& tag) {
    std::filesystem::path d = std::filesystem::temp_directory_path() / ("vkshade-" + tag + "-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
}

inline std::string slurp(const std::filesystem::path& p) {
    std::ifstream f(p, std::ios::binary);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
}

// Runs $VKSHADE_CLI (set by ctest) with args (shell-quoted by the caller)
// after an optional environment prefix; stdout and stderr go through `dir`.
inline CliRun runCli(const std::filesystem::path& dir, const std::string& args, const std::string& env = "") {
    const char* cli = std::getenv("VKSHADE_CLI");
    EXPECT_NE(cli, nullptr) << "VKSHADE_CLI is not set (run through ctest)";
    const std::string cmd = env + " '" + std::string(cli ? cli : "vkshade") + "' " + args + " > '" +
                            (dir / "stdout").string() + "' 2> '" + (dir / "stderr").string() + "'";
    const auto start = std::chrono::steady_clock::now();
    const int status = std::system(cmd.c_str());
    CliRun r;
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(dir / "stdout");
    r.err = slurp(dir / "stderr");
    return r;
}

} // namespace vkshade::test

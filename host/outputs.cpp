#include "outputs.h"

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <system_error>

#include <sys/wait.h>
#include <unistd.h>

#include "error.h"

namespace vkshade {

namespace fs = std::filesystem;

std::vector<std::string> splitList(std::string_view s, char separator) {
    std::vector<std::string> items;
    std::size_t start = 0;
    for (;;) {
        std::size_t comma = s.find(separator, start);
        items.emplace_back(s.substr(start, comma == std::string_view::npos ? s.npos : comma - start));
        if (comma == std::string_view::npos) break;
        start = comma + 1;
    }
    return items;
}

std::pair<int, int> parseSize(const std::string& s, const char* option) {
    constexpr int kMaxSize = 65536;
    int w = 0, h = 0;
    char x = 0, extra = 0;
    if (std::sscanf(s.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X') || w <= 0 ||
        h <= 0 || w > kMaxSize || h > kMaxSize)
        throw InputError(std::string(option) + ": expected WIDTHxHEIGHT with integers from 1 to " +
                         std::to_string(kMaxSize) + ", got '" + s + "'");
    return {w, h};
}

std::string format(const char* fmt, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, fmt, v);
    return buf;
}

void checkOutputFolder(const char* option, const fs::path& file) {
    fs::path dir = file.parent_path().empty() ? fs::path(".") : file.parent_path();
    std::error_code ec;
    if (!fs::is_directory(dir, ec))
        throw InputError(std::string(option) + ": " + file.string() + ": the folder " + dir.string() +
                         " does not exist");
    if (::access(dir.c_str(), W_OK) != 0)
        throw InputError(std::string(option) + ": " + file.string() + ": cannot write in " + dir.string());
}

std::string findOnPath(const std::string& program) {
    const char* path = std::getenv("PATH");
    for (const std::string& dir : splitList(path ? path : "", ':')) {
        fs::path candidate = fs::path(dir.empty() ? "." : dir) / program;
        if (::access(candidate.c_str(), X_OK) == 0) return candidate.string();
    }
    return {};
}

fs::path temporaryPath(const fs::path& file) {
    fs::path tmp = file;
    tmp.replace_filename(file.stem().string() + ".tmp-" + std::to_string(::getpid()) + file.extension().string());
    return tmp;
}

PendingFiles::~PendingFiles() {
    std::error_code ec;
    for (const auto& f : files) fs::remove(f.first, ec);
}

fs::path PendingFiles::add(const fs::path& file) {
    files.push_back({temporaryPath(file), file});
    return files.back().first;
}

void PendingFiles::commit() {
    while (!files.empty()) {
        const auto [tmp, file] = files.front();
        std::error_code ec;
        fs::rename(tmp, file, ec);
        if (ec) throw RenderError("cannot rename " + tmp.string() + " to " + file.string() + ": " + ec.message());
        files.erase(files.begin());
    }
}

void writeText(const fs::path& file, const std::string& text) {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out << text;
    out.close();
    if (!out) throw RenderError("cannot write " + file.string());
}

std::string gnuplotQuote(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("''") : std::string(1, c);
    return q + "'";
}

void runGnuplot(const std::string& gnuplot, const std::string& script, const fs::path& output, const char* option) {
    std::string command = "'"; // sh single quotes; a quote inside becomes '\''
    for (char c : gnuplot) command += c == '\'' ? std::string("'\\''") : std::string(1, c);
    command += "'";
    auto oldPipe = std::signal(SIGPIPE, SIG_IGN); // a dead gnuplot fails the write, not the process
    FILE* pipe = ::popen(command.c_str(), "w");
    if (!pipe) {
        std::signal(SIGPIPE, oldPipe);
        throw RenderError(std::string(option) + ": cannot run " + gnuplot);
    }
    bool written = std::fwrite(script.data(), 1, script.size(), pipe) == script.size();
    int status = ::pclose(pipe);
    std::signal(SIGPIPE, oldPipe);
    std::error_code ec;
    if (!written || status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) != 0 || !fs::exists(output, ec))
        throw RenderError(std::string(option) + ": gnuplot failed" +
                          (status != -1 && WIFEXITED(status) ? " (exit " + std::to_string(WEXITSTATUS(status)) + ")"
                                                             : std::string()));
}

} // namespace vkshade

// What the commands that write files and plots share (bench, compare,
// profile): option parsing, output folders checked before the work, files
// written to a temporary and renamed, gnuplot run through a pipe. Internal
// to the library and the command line; not installed.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace vkshade {

// The items of s between separators (an empty s is one empty item).
std::vector<std::string> splitList(std::string_view s, char separator = ',');

// "WxH" -> (W, H), each from 1 to 65536 (the scene format's limit). Throws
// InputError naming `option`.
std::pair<int, int> parseSize(const std::string& s, const char* option = "--size");

// printf of one number into a string.
std::string format(const char* fmt, double v);

// Throws InputError naming `option` and the file unless the folder `file`
// would be written in exists and is writable.
void checkOutputFolder(const char* option, const std::filesystem::path& file);

// The first executable `program` on PATH, or "" when there is none.
std::string findOnPath(const std::string& program);

// "name.ext" -> "name.tmp-<pid>.ext" in the same folder, so that rename is atomic.
std::filesystem::path temporaryPath(const std::filesystem::path& file);

// Temporaries written for final files: commit() renames every one onto its
// file; whatever is still pending at destruction is removed, so a failure
// leaves no partial output.
struct PendingFiles {
    std::vector<std::pair<std::filesystem::path, std::filesystem::path>> files; // (temporary, final)
    PendingFiles() = default;
    PendingFiles(const PendingFiles&) = delete;
    PendingFiles& operator=(const PendingFiles&) = delete;
    ~PendingFiles();
    // A temporary for `file`, pending from now on.
    std::filesystem::path add(const std::filesystem::path& file);
    void commit(); // throws RenderError when a rename fails
};

// Writes text to `file` (a temporary, usually). Throws RenderError.
void writeText(const std::filesystem::path& file, const std::string& text);

// A gnuplot single-quoted string ('' is a quote inside one).
std::string gnuplotQuote(const std::string& s);

// Feeds `script` to the gnuplot at `gnuplot`, which must write `output`.
// Throws RenderError naming `option`.
void runGnuplot(const std::string& gnuplot, const std::string& script, const std::filesystem::path& output,
                const char* option);

} // namespace vkshade

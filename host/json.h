// Strict JSON reading, shared by the scene parser and the mesh loader's glTF
// checks: nlohmann's parser, driven through SAX so that a duplicate key is an
// error. (nlohmann keeps an object's last value for a key; other readers keep
// the first, rapidjson's lookups among them, which assimp's glTF readers use:
// a file read one way by a check and another by its reader.)
#pragma once

#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace vkshade {

// ordered_json keeps keys in file order (the scene parser reports the first
// unknown key in the file).
using Json = nlohmann::ordered_json;

// Parses text, one JSON value. Throws InputError, on one line:
// "NAME: malformed JSON at line L, column C: PROBLEM" or
// "NAME: /POINTER: duplicate key \"KEY\"".
Json parseStrictJson(std::string_view text, const std::string& name);

// s with each control character written as \xNN, so that a message stays on one line.
std::string oneLine(std::string_view s);

// s as a JSON string literal (invalid UTF-8 replaced).
std::string jsonQuoted(std::string_view s);

} // namespace vkshade

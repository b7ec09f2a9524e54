#include "json.h"

#include <algorithm>
#include <cstdio>
#include <optional>
#include <unordered_set>
#include <utility>
#include <vector>

#include "error.h"

namespace vkshade {

namespace {

using Pointer = Json::json_pointer;

// Byte offset -> 1-based line and the column count nlohmann uses (characters
// read on the current line, including the offending one).
std::pair<std::size_t, std::size_t> lineColumn(std::string_view text, std::size_t position) {
    std::size_t line = 1, lineStart = 0;
    for (std::size_t i = 0; i < std::min(position, text.size()); ++i)
        if (text[i] == '\n') {
            ++line;
            lineStart = i + 1;
        }
    return {line, position - lineStart};
}

// nlohmann's "[json.exception.parse_error.101] parse error at line 1, column 5:
// syntax error ..." without the prefixes.
std::string parseProblem(const char* what) {
    std::string_view s = what;
    if (auto p = s.find("] "); s.starts_with("[json.exception.") && p != s.npos) s.remove_prefix(p + 2);
    if (s.starts_with("parse error")) {
        if (auto p = s.find(": "); p != s.npos) s.remove_prefix(p + 2);
    }
    return std::string(s);
}

// Builds the document through SAX so that duplicate keys (which nlohmann
// would silently resolve to the last one) are an error with their pointer.
// Each open object's keys are kept in a hash set and its members appended to
// ordered_json's vector directly: ordered_json finds a key by a linear search,
// and 200,000 keys in one object took longer than 30 s that way.
class StrictBuilder : public nlohmann::json_sax<Json> {
  public:
    explicit StrictBuilder(std::string file) : file_(std::move(file)) {}

    Json root;
    std::optional<std::size_t> errorPosition;
    std::string errorText;

    bool null() override { return add(Json(nullptr)); }
    bool boolean(bool v) override { return add(Json(v)); }
    bool number_integer(number_integer_t v) override { return add(Json(v)); }
    bool number_unsigned(number_unsigned_t v) override { return add(Json(v)); }
    bool number_float(number_float_t v, const string_t&) override { return add(Json(v)); }
    bool string(string_t& v) override { return add(Json(std::move(v))); }
    bool binary(binary_t& v) override { return add(Json::binary(std::move(v))); }
    bool start_object(std::size_t) override { return open(Json::object()); }
    bool start_array(std::size_t) override { return open(Json::array()); }
    bool end_object() override { return close(); }
    bool end_array() override { return close(); }

    bool key(string_t& k) override {
        if (!stack_.back().keys.insert(k).second)
            throw InputError(
                oneLine(file_ + ": " + (path() / k).to_string() + ": duplicate key " + jsonQuoted(k)));
        stack_.back().key = std::move(k);
        return true;
    }

    bool parse_error(std::size_t position, const std::string&,
                     const nlohmann::detail::exception& ex) override {
        errorPosition = position;
        errorText = parseProblem(ex.what());
        return false;
    }

  private:
    struct Frame {
        Json* value;
        std::string key;   // pending key inside an object
        std::string token; // this value's reference token in its parent
        std::unordered_set<std::string> keys; // an object's keys so far
    };

    Json* insert(Json&& v, std::string& token) {
        if (stack_.empty()) {
            root = std::move(v);
            return &root;
        }
        Frame& top = stack_.back();
        if (top.value->is_array()) {
            token = std::to_string(top.value->size());
            top.value->push_back(std::move(v));
            return &top.value->back();
        }
        token = top.key;
        // The key is new (key() checked): append it, as ordered_json's own
        // insertion would after its search.
        auto& members = static_cast<Json::object_t::Container&>(top.value->get_ref<Json::object_t&>());
        members.emplace_back(top.key, std::move(v));
        return &members.back().second;
    }

    bool add(Json&& v) {
        std::string token;
        insert(std::move(v), token);
        return true;
    }

    bool open(Json&& v) {
        std::string token;
        Json* p = insert(std::move(v), token);
        stack_.push_back({p, {}, std::move(token)});
        return true;
    }

    bool close() {
        stack_.pop_back();
        return true;
    }

    Pointer path() const {
        Pointer p;
        for (std::size_t i = 1; i < stack_.size(); ++i)
            p /= stack_[i].token;
        return p;
    }

    std::string file_;
    std::vector<Frame> stack_;
};

} // namespace

// Replaces control characters so that a message stays on one line.
std::string oneLine(std::string_view s) {
    std::string out;
    out.reserve(s.size());
    for (char c : s) {
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\x%02x", static_cast<unsigned char>(c));
            out += buf;
        } else {
            out += c;
        }
    }
    return out;
}

std::string jsonQuoted(std::string_view s) {
    return Json(std::string(s)).dump(-1, ' ', false, Json::error_handler_t::replace);
}

Json parseStrictJson(std::string_view text, const std::string& name) {
    StrictBuilder builder(name);
    if (!Json::sax_parse(text.begin(), text.end(), &builder)) {
        auto [line, column] = lineColumn(text, builder.errorPosition.value_or(0));
        throw InputError(oneLine(name + ": malformed JSON at line " + std::to_string(line) + ", column " +
                                 std::to_string(column) + ": " + builder.errorText));
    }
    return std::move(builder.root);
}

} // namespace vkshade

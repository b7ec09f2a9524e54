#include "mesh.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <unordered_map>
#include <vector>

#include <assimp/BaseImporter.h>
#include <assimp/DefaultIOSystem.h>
#include <assimp/Importer.hpp>
#include <assimp/ParsingUtils.h>
#include <assimp/fast_atof.h>
#include <assimp/importerdesc.h>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <glm/gtc/matrix_inverse.hpp>
#include <nlohmann/json.hpp>

#include "error.h"
#include "json.h"

namespace vkshade {

namespace {

// No normal generation, smoothing, vertex joining or degenerate removal:
// vkshade averages normals itself (spec "Normals") and keeps every face. The
// file is read and validated first, then triangulated (see loadMesh).
constexpr unsigned kTriangulate = aiProcess_Triangulate;

std::string plainLine(std::string s) {
    for (char& c : s)
        if (static_cast<unsigned char>(c) < 0x20) c = ' ';
    while (!s.empty() && s.back() == ' ')
        s.pop_back();
    return s;
}

// aiMatrix4x4 is row-major (a1..a4 is the first row); glm is column-major.
glm::dmat4 toGlm(const aiMatrix4x4& m) {
    glm::dmat4 r;
    for (int row = 0; row < 4; ++row)
        for (int col = 0; col < 4; ++col)
            r[col][row] = m[row][col];
    return r;
}

// The accumulated transform of the first node, depth-first from the root,
// that references each mesh; identity for a mesh no node references.
std::vector<glm::dmat4> meshTransforms(const aiScene& scene) {
    std::vector<glm::dmat4> transforms(scene.mNumMeshes, glm::dmat4(1.0));
    std::vector<bool> seen(scene.mNumMeshes, false);
    struct Entry {
        const aiNode* node;
        glm::dmat4 parent;
    };
    std::vector<Entry> stack;
    if (scene.mRootNode) stack.push_back({scene.mRootNode, glm::dmat4(1.0)});
    while (!stack.empty()) {
        Entry e = stack.back();
        stack.pop_back();
        glm::dmat4 m = e.parent * toGlm(e.node->mTransformation);
        for (unsigned i = 0; i < e.node->mNumMeshes; ++i) {
            unsigned mesh = e.node->mMeshes[i];
            if (mesh < scene.mNumMeshes && !seen[mesh]) {
                seen[mesh] = true;
                transforms[mesh] = m;
            }
        }
        // Children pushed in reverse so that they are visited in order.
        for (unsigned i = e.node->mNumChildren; i-- > 0;)
            stack.push_back({e.node->mChildren[i], m});
    }
    return transforms;
}

bool finite(const glm::vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// assimp's default material: the OBJ and STL importers name it
// AI_DEFAULT_MATERIAL_NAME; the OFF, PLY and glTF importers generate an
// unnamed one (white, or 0.6 grey) for files that have none. So an unnamed
// material counts as the default too, including an unnamed glTF material.
std::optional<Material> meshMaterial(const aiScene& scene, unsigned index) {
    if (scene.mNumMaterials == 0 || index >= scene.mNumMaterials) return std::nullopt;
    const aiMaterial& m = *scene.mMaterials[index];
    aiString name;
    if (m.Get(AI_MATKEY_NAME, name) != AI_SUCCESS || name.length == 0 ||
        std::strcmp(name.C_Str(), AI_DEFAULT_MATERIAL_NAME) == 0)
        return std::nullopt;
    Material out;
    // A field the file lacks, or gives as a value a scene could not (non-finite
    // or negative: pow(0, -n) is infinite), keeps Material's default.
    auto colour = [&](const char* key, unsigned type, unsigned idx, glm::vec3& field) {
        aiColor3D c;
        if (m.Get(key, type, idx, c) != AI_SUCCESS) return;
        glm::vec3 v(c.r, c.g, c.b);
        if (finite(v) && v.x >= 0.0f && v.y >= 0.0f && v.z >= 0.0f) field = v;
    };
    colour(AI_MATKEY_COLOR_AMBIENT, out.ka);
    colour(AI_MATKEY_COLOR_DIFFUSE, out.kd);
    colour(AI_MATKEY_COLOR_SPECULAR, out.ks);
    float shininess = 0.0f;
    if (m.Get(AI_MATKEY_SHININESS, shininess) == AI_SUCCESS && std::isfinite(shininess) && shininess >= 0.0f)
        out.shininess = shininess;
    // MTL's d (opacity) and Tr (1 - d): assimp gives both as the opacity.
    float opacity = 1.0f;
    if (m.Get(AI_MATKEY_OPACITY, opacity) == AI_SUCCESS && opacity >= 0.0f && opacity <= 1.0f)
        out.transparency = 1.0f - opacity;
    return out;
}

// ---------------------------------------------------------------------------
// Declared sizes. assimp trusts the counts a file declares: the OFF and PLY
// importers allocate (and loop over) them before reading any data, so a
// 100-byte OFF declaring 4e9 vertices allocates tens of GB and a PLY face
// list declaring 3e8 indices takes 5 GB and half a minute; the glTF importer
// copies a node for every parent that lists it (26 levels of two references
// to one child make 2^26 nodes) and recurses once per level (a chain of
// 20,000 nodes overflows the stack). Before assimp sees a file, refuse what
// its size cannot hold. Counts are parsed saturating, in 64 bits.

constexpr std::uint64_t kSaturated = std::numeric_limits<std::uint64_t>::max();
constexpr std::uint64_t kMaxCount = std::numeric_limits<std::uint32_t>::max(); // assimp's counts are 32-bit
constexpr std::uint64_t kMaxGltfNodes = std::uint64_t(1) << 20; // after assimp copies shared nodes
constexpr std::size_t kMaxGltfDepth = 1024;                     // assimp recurses once per level

std::string lowercase(std::string s) {
    for (char& c : s)
        c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

bool isSpace(char c) {
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}

std::uint64_t saturatingMulAdd(std::uint64_t a, std::uint64_t b, std::uint64_t c) {
    if (b != 0 && a > (kSaturated - c) / b) return kSaturated;
    return a * b + c;
}

// Leading decimal digits of s from pos (advanced past them); nullopt when none.
std::optional<std::uint64_t> parseCount(std::string_view s, std::size_t& pos) {
    std::size_t start = pos;
    std::uint64_t v = 0;
    while (pos < s.size() && s[pos] >= '0' && s[pos] <= '9')
        v = saturatingMulAdd(v, 10, std::uint64_t(s[pos++] - '0'));
    if (pos == start) return std::nullopt;
    return v;
}

std::string fileTooSmall(const std::string& name, const std::string& declared, std::uint64_t bytes) {
    return name + ": declares " + declared + ", more than its " + std::to_string(bytes) +
           " bytes hold (truncated or corrupt)";
}

std::string readPrefix(const std::filesystem::path& file, std::size_t limit) {
    std::ifstream in(file, std::ios::binary);
    std::string s(limit, '\0');
    in.read(s.data(), static_cast<std::streamsize>(limit));
    s.resize(static_cast<std::size_t>(std::max<std::streamsize>(in.gcount(), 0)));
    return s;
}

// At most how many lines assimp can read from text (LF, CRLF or CR endings).
std::uint64_t lineCount(std::string_view text) {
    const auto lf = std::count(text.begin(), text.end(), '\n');
    const auto cr = std::count(text.begin(), text.end(), '\r');
    return 1 + static_cast<std::uint64_t>(std::max(lf, cr));
}

// An OBJ's `l` statements, as assimp's OBJ reader reads them: its line
// buffer (IOStreamBuffer::getNextDataLine: a statement ends at a \r, \n,
// \0 or \f, and a '\\' before a line end continues it after the next \n)
// and its face parser (ObjFileParser::getFace, with ::atoi at each
// character that is not a space, '/' or a line end). assimp turns a line
// of n vertices into n - 1 segments and copies 2n - 2 vertices, except that
// for n = 1 it copies one vertex it did not count: a later line of three or
// more vertices then writes past the mesh's vertex array (found by
// fuzz_mesh: a 701-byte file corrupted the heap, "malloc(): corrupted top
// size"). Refused: an `l` statement of one vertex, and one that sends the
// parser past its end into bytes that earlier statements left in its
// buffer (an index after a normal's slot, or a vertical tab that ::atoi
// skips together with the line end), where no count can be known.
void checkObjLines(std::string_view text, const std::string& name) {
    const std::size_t size = text.size();
    auto at = [&](std::size_t i) { return i < size ? text[i] : '\n'; };
    auto lineEnd = [](char c) { return c == '\r' || c == '\n' || c == '\0' || c == '\f'; };
    auto space = [&](char c) { return c == ' ' || c == '\t' || lineEnd(c); }; // IsSpaceOrNewLine
    auto refuse = [&](std::size_t start, const std::string& what) {
        const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(start), '\n');
        throw InputError(name + ": line " + std::to_string(line) + ": " + what);
    };
    bool vt = false, vn = false; // texture coordinates and normals read so far
    std::string s;
    for (std::size_t pos = 0; pos < size;) {
        const std::size_t start = pos;
        char first = '\0', second = '\0'; // the statement's, after any continuation
        std::size_t copied = 0;
        s.clear();
        for (;;) {
            if (at(pos) == '\\' && lineEnd(at(pos + 1))) {
                ++pos;
                while (pos < size && text[pos] != '\n')
                    ++pos;
                ++pos;
            } else if (lineEnd(at(pos))) {
                break;
            }
            const char c = at(pos);
            first = copied == 0 ? c : first;
            second = copied == 1 ? c : second;
            ++copied;
            if (first == 'l') s += c;
            if (++pos >= size) break;
        }
        ++pos;
        vt = vt || (first == 'v' && second == 't');
        vn = vn || (first == 'v' && second == 'n');
        if (first != 'l') continue;
        s += '\n';
        std::size_t p = 0;
        while (p < s.size() && !space(s[p])) // the keyword (getNextToken)
            ++p;
        while (p < s.size() && space(s[p]) && !lineEnd(s[p]))
            ++p;
        int vertices = 0, slot = 0;
        for (; p < s.size() && !lineEnd(s[p]);) {
            int step = 1;
            if (s[p] == '/') {
                ++slot;
            } else if (space(s[p])) {
                slot = 0;
            } else {
                if (std::isspace(static_cast<unsigned char>(s[p])) &&
                    s.find_first_not_of(" \t\n\v\f\r", p) == std::string::npos)
                    refuse(start, "an 'l' statement that assimp's reader would read past its end");
                const int value = std::atoi(s.c_str() + p);
                for (int t = value < 0 ? (++step, value) : value; (t /= 10) != 0;)
                    ++step;
                if (slot == 1 && !vt && vn) slot = 2; // no texture coordinates: the normal's slot
                if (value == 0) return;               // assimp: "Invalid face index"
                if (slot == 0) ++vertices;
                if (slot > 2) refuse(start, "an 'l' statement that assimp's reader would read past its end");
            }
            p += static_cast<std::size_t>(step);
        }
        if (vertices == 1)
            refuse(start, "an 'l' statement of one vertex (assimp 5.2 would write past its vertex array)");
    }
}

// OFF, as assimp's OFF reader (OFFLoader.cpp) reads it, with assimp's own
// parsing functions: the header's flags ST, C, N, 4 and n, in that order,
// then OFF, an optional dimension, and the vertex, face and edge counts
// (strtoul10: 32 bits, wrapping), its tokens apart by spaces, line ends and
// lines that start with '#' (NextToken: such a comment ends at a \r as well
// as a \n). The reader allocates every vertex and face the header declares,
// then reads a line for each (GetNextLine). Refused: more vertices and faces
// than the file has lines (a 74-byte file whose comment ended at a \r took
// 2.2 GB, found by fuzz_mesh); and more face lines of 0 or over 9 vertices
// than it declares faces: the reader drops each such line and counts its
// faces down without counting the line read, so the count wraps to about
// 2^32 and assimp's validation reads on past the faces' array.
void checkOff(std::string_view file, const std::string& name) {
    // assimp's buffer: without a UTF-8 byte-order mark (TextFileToBuffer
    // drops it), NUL-terminated.
    const std::string text(file.starts_with("\xef\xbb\xbf") ? file.substr(3) : file);
    const char* car = text.c_str();
    const char* const end = car + text.size() + 1;
    auto nextToken = [&] {
        Assimp::SkipSpacesAndLineEnd(&car);
        while (car < end && (*car == '#' || *car == '\n' || *car == '\r')) {
            Assimp::SkipLine(&car);
            Assimp::SkipSpacesAndLineEnd(&car);
        }
    };
    nextToken();
    bool dimension = false;
    if (car < end - 2 && car[0] == 'S' && car[1] == 'T') car += 2;
    if (car < end - 1 && car[0] == 'C') ++car;
    if (car < end - 1 && car[0] == 'N') ++car;
    if (car < end - 1 && car[0] == '4') ++car;
    if (car < end - 1 && car[0] == 'n') {
        dimension = true;
        ++car;
    }
    if (car < end - 3 && car[0] == 'O' && car[1] == 'F' && car[2] == 'F') {
        car += 3;
        nextToken();
    } else {
        nextToken();
        if (car >= end - 1 || *car < '0' || *car > '9') return; // assimp: "Header is invalid"
    }
    if (dimension) {
        if (Assimp::strtoul10(car, &car) > 3) return; // assimp refuses more than 3 coordinates
        nextToken();
    }
    nextToken();
    const unsigned vertices = Assimp::strtoul10(car, &car);
    nextToken();
    const unsigned faces = Assimp::strtoul10(car, &car);
    nextToken();
    Assimp::strtoul10(car, &car); // the edge count
    nextToken();
    if (vertices == 0 || faces == 0) return; // assimp refuses the header
    if (std::uint64_t(vertices) + faces > lineCount(std::string_view(car, static_cast<std::size_t>(end - 1 - car))))
        throw InputError(fileTooSmall(
            name, std::to_string(vertices) + " vertices and " + std::to_string(faces) + " faces", file.size()));
    char line[Assimp::BufferSize + 1]; // GetNextLine ends a full line's copy one past it
    const char* buffer = car;
    for (unsigned i = 0; i < vertices && Assimp::GetNextLine(buffer, line); ++i) {
    }
    std::uint64_t dropped = 0;
    for (unsigned read = 0; read < faces && Assimp::GetNextLine(buffer, line);) {
        const char* sz = line;
        Assimp::SkipSpaces(&sz);
        const unsigned n = Assimp::strtoul10(sz, &sz);
        if (n != 0 && n <= 9) {
            ++read;
        } else if (++dropped > faces) {
            throw InputError(name + ": has more face lines of 0 or over 9 vertices than the " +
                             std::to_string(faces) + " faces it declares (assimp would count its faces below zero)");
        }
    }
}

struct PlyProperty {
    bool list = false;
    int countType = -1; // index into kPlyTypes; -1: a type assimp does not know
    int type = -1;
};

struct PlyElement {
    std::string name;
    std::uint64_t count = 0;
    std::vector<PlyProperty> properties;
};

struct PlyType {
    const char* names[2];
    int size;
    bool isSigned, isFloat;
};
constexpr PlyType kPlyTypes[] = {
    {{"char", "int8"}, 1, true, false},      {{"uchar", "uint8"}, 1, false, false},
    {{"short", "int16"}, 2, true, false},    {{"ushort", "uint16"}, 2, false, false},
    {{"int", "int32"}, 4, true, false},      {{"uint", "uint32"}, 4, false, false},
    {{"float", "float32"}, 4, true, true},   {{"double", "float64"}, 8, true, true},
};

std::optional<int> plyType(std::string_view s) {
    for (int i = 0; i < int(std::size(kPlyTypes)); ++i)
        if (s == kPlyTypes[i].names[0] || s == kPlyTypes[i].names[1]) return i;
    return std::nullopt;
}

std::vector<std::string_view> words(std::string_view line) {
    std::vector<std::string_view> out;
    std::size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && isSpace(line[i]))
            ++i;
        std::size_t start = i;
        while (i < line.size() && !isSpace(line[i]))
            ++i;
        if (i > start) out.push_back(line.substr(start, i - start));
    }
    return out;
}

// A list's length as assimp converts it to unsigned: negative and huge values saturate.
std::uint64_t listLength(double v) {
    if (!(v >= 0.0)) return kSaturated;
    if (v >= 18446744073709549568.0) return kSaturated;
    return static_cast<std::uint64_t>(v);
}

std::uint64_t binaryListLength(const unsigned char* p, int type, bool bigEndian) {
    const PlyType& t = kPlyTypes[type];
    unsigned char b[8];
    for (int i = 0; i < t.size; ++i)
        b[i] = bigEndian ? p[t.size - 1 - i] : p[i]; // to little-endian
    std::uint64_t u = 0;
    for (int i = t.size; i-- > 0;)
        u = (u << 8) | b[i];
    if (t.isFloat) {
        if (t.size == 4) {
            float f;
            std::uint32_t u32 = static_cast<std::uint32_t>(u);
            std::memcpy(&f, &u32, 4);
            return listLength(f);
        }
        double d;
        std::memcpy(&d, &u, 8);
        return listLength(d);
    }
    if (t.isSigned && (u >> (8 * t.size - 1)) != 0) return kSaturated; // negative
    return u;
}

// An ASCII PLY's data lines as assimp's line reader (IOStreamBuffer::
// getNextLine) gives them, one an element instance: where a line starts at a
// line end (\r, \n, \0 or \f), it skips past the next \n; the line then runs
// to the next line end, which it consumes. So "a\r\nb", "a\0b" and "a\n\nb"
// are two lines, "a\n\n\nb" three (the middle one empty).
class AssimpLines {
  public:
    explicit AssimpLines(std::string_view text) : text_(text) {}

    bool next(std::string_view& line) {
        if (pos_ >= text_.size()) return false;
        if (isLineEnd(text_[pos_])) {
            const std::size_t newline = text_.find('\n', pos_);
            if (newline == text_.npos || newline + 1 >= text_.size()) return false;
            pos_ = newline + 1;
        }
        std::size_t end = pos_;
        while (end < text_.size() && !isLineEnd(text_[end]))
            ++end;
        line = text_.substr(pos_, end - pos_);
        pos_ = end + 1;
        return true;
    }

  private:
    static bool isLineEnd(char c) { return c == '\r' || c == '\n' || c == '\0' || c == '\f'; }
    std::string_view text_;
    std::size_t pos_ = 0;
};

// The element names assimp's PLY reader knows (PLY::Element::ParseSemantic,
// TextureFile aside): it reads their count and instances.
bool knownPlyElement(std::string_view n) {
    return n == "vertex" || n == "face" || n == "tristrips" || n == "edge" || n == "material";
}

// One value of the type as assimp's reader takes it at s (strtoul10 for the
// unsigned types, strtol10 for the signed ones, fast_atoreal_move for float
// and double: assimp's own functions): the characters it takes, and its value
// as a list length. nullopt: assimp gives up on the file there.
// (What fast_atoreal_move throws: assimp's DeadlyImportError is not part of
// the library's exported API.)
struct NotANumber {
    template <typename... Parts> explicit NotANumber(Parts&&...) {}
};

std::optional<std::size_t> plyValue(const char* s, const PlyType& type, std::uint64_t& length) {
    const char* out = s;
    try {
        if (type.isFloat && type.size == 4) {
            float f = 0.0f;
            out = Assimp::fast_atoreal_move<float, NotANumber>(s, f);
            length = listLength(f);
        } else if (type.isFloat) {
            double d = 0.0;
            out = Assimp::fast_atoreal_move<double, NotANumber>(s, d);
            length = listLength(d);
        } else if (type.isSigned) {
            length = static_cast<unsigned>(Assimp::strtol10(s, &out)); // as assimp converts it
        } else {
            length = Assimp::strtoul10(s, &out);
        }
    } catch (const NotANumber&) {
        return std::nullopt;
    }
    return static_cast<std::size_t>(out - s);
}

// The message for instance i of e declaring a list of n values (kSaturated:
// negative or beyond 64 bits) that the file cannot hold.
std::string plyListTooLong(const std::string& name, const PlyElement& e, std::uint64_t i, std::uint64_t n) {
    return name + ": " + plainLine(e.name) + " " + std::to_string(i) + " declares a list of " +
           (n == kSaturated ? std::string("a negative or huge number of") : std::to_string(n)) +
           " values, more than the file holds";
}

// Reads an ASCII instance of element e from its line as assimp's reader
// does (PLY::PropertyInstance::ParseInstance), for the list lengths it
// allocates: one above what the rest of the line has room for is refused.
// So is a list after a property that ends the line: the reader then skips
// the '\n' that its line buffer holds after the line and reads on into what
// earlier, longer lines left there (stale bytes: a 411-byte file made it
// allocate 18 GB). false: assimp gives up on the file at this instance.
// buffer: scratch, reused from line to line.
bool readPlyInstance(std::string_view line, const PlyElement& e, std::uint64_t index, const std::string& name,
                     std::string& buffer) {
    buffer.assign(line);
    buffer += '\n'; // and c_str()'s NUL
    const std::size_t end = line.size();
    std::size_t c = 0;
    auto skip = [&](std::string_view chars) { // SkipSpaces, SkipSpacesAndLineEnd
        while (c < buffer.size() && chars.find(buffer[c]) != chars.npos)
            ++c;
    };
    for (std::size_t k = 0; k < e.properties.size(); ++k) {
        const PlyProperty& p = e.properties[k];
        if (c > end) { // past the line: stale bytes, of which a list takes its length
            for (std::size_t rest = k; rest < e.properties.size(); ++rest)
                if (e.properties[rest].list)
                    throw InputError(name + ": " + plainLine(e.name) + " " + std::to_string(index) +
                                     " has fewer values than its properties (assimp would read a list's length "
                                     "from past the end of its line)");
            return true;
        }
        skip(" \t");
        if (c == end) return true; // at the line's end: this property and the rest read nothing
        std::uint64_t n = 0;
        const std::size_t start = c;
        const auto taken = plyValue(buffer.c_str() + c, kPlyTypes[p.list ? p.countType : p.type], n);
        if (!taken) return false;
        c += *taken;
        if (p.list) {
            if (n > end - start) throw InputError(plyListTooLong(name, e, index, n));
            for (std::uint64_t j = 0; j < n; ++j) {
                skip(" \t");
                if (c == end) return true; // the list's values end the line: nothing more is read
                std::uint64_t unused = 0;
                const auto value = plyValue(buffer.c_str() + c, kPlyTypes[p.type], unused);
                if (!value) return false;
                if (*value == 0) break; // the rest take nothing either
                c += *value;
            }
        }
        skip(" \t\r\n");
    }
    return true;
}

// PLY: each ASCII element instance is one line (assimp reads line by line);
// a binary instance takes its properties' bytes. A list may not declare more
// values than its line has bytes (ASCII) or than the file has left (binary).
// The header starts at `first` (assimpFirstLine).
void checkPly(std::string_view text, std::size_t first, const std::string& name) {
    const std::uint64_t fileSize = text.size();
    std::vector<PlyElement> elements;
    std::string format;
    std::size_t pos = first;
    bool ended = false;
    bool inProperties = false; // the line before was an element's or one of its properties
    while (pos < text.size() && !ended) {
        std::size_t eol = text.find('\n', pos);
        if (eol == text.npos) eol = text.size();
        const std::string_view line = text.substr(pos, eol - pos);
        const std::vector<std::string_view> w = words(line);
        pos = std::min(eol + 1, text.size());
        // assimp ends a line at \r, \0 or \f as well as \n, and splits words
        // at spaces and tabs only: a header line with another control
        // character is read differently by these checks and by assimp.
        for (std::size_t i = 0; i < line.size(); ++i) {
            const unsigned char c = static_cast<unsigned char>(line[i]);
            if ((c < 0x20 || c == 0x7f) && c != '\t' && !(c == '\r' && i + 1 == line.size()))
                throw InputError(name + ": PLY header holds a control character (byte " + std::to_string(c) + ")");
        }
        const bool wasInProperties = inProperties;
        inProperties = false;
        if (w.empty()) continue;
        // assimp matches the keywords exactly, case and all (only the magic
        // ignores case), and ignores lines it does not know.
        const std::string_view keyword = w[0];
        if (lowercase(std::string(keyword)) == "end_header") {
            // Exactly "end_header" and a newline: assimp never reads a last line
            // without its newline, and bytes after the word (a vertical tab and
            // data) send its binary reader off the end of its buffer.
            if (line != "end_header" && line != "end_header\r")
                throw InputError(name + ": PLY header's end_header line is not exactly \"end_header\"");
            ended = eol < text.size();
        } else if (keyword == "format" && w.size() >= 2) {
            if (!format.empty()) throw InputError(name + ": PLY header has more than one format line");
            format = std::string(w[1]);
        } else if (keyword == "element" && w.size() >= 2) {
            // assimp 5.2 sizes its arrays by the first "vertex" (or "face")
            // element and fills them from all: a second one writes past them.
            for (const PlyElement& e : elements)
                if (e.name == w[1])
                    throw InputError(name + ": PLY header declares element '" + plainLine(e.name) + "' twice");
            // assimp reads the count after the names it knows; after any other
            // name it reads the name's own leading digits (none: 0), and after
            // TextureFile nothing (found by fuzz_mesh: "element 8888...x 3" had
            // it make billions of instances).
            const std::string_view n = w[1];
            const bool known = knownPlyElement(n);
            std::size_t at = 0;
            const std::uint64_t count = n == "TextureFile" ? 0
                                        : known            ? (w.size() >= 3 ? parseCount(w[2], at).value_or(0) : 0)
                                                           : parseCount(n, at).value_or(0);
            elements.push_back({std::string(n), count, {}});
            inProperties = true;
        } else if (keyword == "property" && !wasInProperties && !elements.empty()) {
            // assimp takes an element's properties from the lines right after
            // it, and whether a comment between them ends the list depends on
            // its version.
            throw InputError(name + ": PLY header: a property line not right after its element or its properties");
        } else if (keyword == "property" && w.size() >= 2 && !elements.empty()) {
            inProperties = true;
            // assimp 5.2 carries on past a type it does not know and can then
            // crash freeing its half-built scene (found by fuzz_mesh): refuse it.
            PlyProperty p;
            if (w[1] == "list") {
                p.list = true;
                p.countType = w.size() >= 3 ? plyType(w[2]).value_or(-1) : -1;
                p.type = w.size() >= 4 ? plyType(w[3]).value_or(-1) : -1;
            } else {
                p.type = plyType(w[1]).value_or(-1);
            }
            if (p.type < 0 || (p.list && p.countType < 0))
                throw InputError(name + ": PLY header: unknown property type in 'property " +
                                 plainLine(std::string(w[1])) + " ...'");
            elements.back().properties.push_back(p);
        }
    }
    // Without end_header (and its newline), assimp 5.2's reader loops forever.
    if (!ended) throw InputError(name + ": PLY header has no end_header line");
    std::string declared; // "8 vertex and 6 face elements"
    for (std::size_t i = 0; i < elements.size(); ++i)
        declared += (i == 0 ? "" : i + 1 == elements.size() ? " and " : ", ") +
                    std::to_string(elements[i].count) + " " + plainLine(elements[i].name);
    declared += elements.size() == 1 && elements[0].count == 1 ? " element" : " elements";
    auto tooSmall = [&] { throw InputError(fileTooSmall(name, declared, fileSize)); };
    for (const PlyElement& e : elements)
        if (e.count > kMaxCount) tooSmall();
    const std::string_view data = text.substr(pos);
    auto listTooLong = [&](const PlyElement& e, std::uint64_t i, std::uint64_t n) {
        throw InputError(plyListTooLong(name, e, i, n));
    };

    if (format == "ascii") {
        // Every instance has a line of its own: assimp reads a missing one's
        // values from what its line buffer last held.
        std::uint64_t lines = 0, instances = 0;
        std::string_view line;
        for (AssimpLines counter(data); counter.next(line);)
            ++lines;
        for (const PlyElement& e : elements)
            instances += e.count;
        if (instances > lines) tooSmall();
        // assimp reads the instances of the elements it knows; it skips the
        // lines of the others.
        AssimpLines reader(data);
        std::string scratch;
        for (const PlyElement& e : elements) {
            const bool read = std::any_of(e.properties.begin(), e.properties.end(),
                                          [](const PlyProperty& p) { return p.list; }) &&
                              knownPlyElement(e.name);
            for (std::uint64_t i = 0; i < e.count && reader.next(line); ++i)
                if (read && !readPlyInstance(line, e, i, name, scratch)) return;
        }
        return;
    }
    // assimp reads any format that starts with "binary_" as binary, big-endian
    // where a 'b' or 'B' follows (found by fuzz_mesh: "binary_little_\xf3...
    // endian" was read as little-endian, its lists unchecked here).
    const bool binary = format.starts_with("binary_");
    const bool bigEndian = binary && format.size() > 7 && (format[7] == 'b' || format[7] == 'B');
    if (!binary) { // whatever assimp makes of it, a byte each
        std::uint64_t instances = 0;
        for (const PlyElement& e : elements)
            instances = std::min(instances + e.count, kSaturated / 2);
        if (instances > data.size() + 1) tooSmall();
        return;
    }
    // The bytes each instance of an element takes outside its lists, and
    // whether its layout is known. Counts are checked as if an instance took
    // at least a byte: assimp loops over them even when they take none.
    auto fixedSize = [](const PlyElement& e, bool& hasList, bool& known) {
        std::uint64_t fixed = 0;
        hasList = false;
        known = true;
        for (const PlyProperty& p : e.properties) {
            const int type = p.list ? p.countType : p.type;
            fixed += type < 0 ? 0 : std::uint64_t(kPlyTypes[type].size);
            hasList = hasList || p.list;
            known = known && p.type >= 0 && (!p.list || p.countType >= 0);
        }
        return fixed;
    };
    std::uint64_t at = 0; // offset into data
    for (std::size_t ei = 0; ei < elements.size(); ++ei) {
        const PlyElement& e = elements[ei];
        bool hasList = false, known = true;
        const std::uint64_t fixed = fixedSize(e, hasList, known);
        if (!known) { // where the next element starts is unknown: all that is left must fit
            std::uint64_t least = 0;
            for (std::size_t k = ei; k < elements.size(); ++k)
                least = saturatingMulAdd(elements[k].count,
                                         std::max<std::uint64_t>(fixedSize(elements[k], hasList, known), 1), least);
            if (least > data.size() - at) tooSmall();
            return;
        }
        if (saturatingMulAdd(e.count, std::max<std::uint64_t>(fixed, 1), 0) > data.size() - at) tooSmall();
        if (!hasList) {
            at += e.count * fixed;
            continue;
        }
        for (std::uint64_t i = 0; i < e.count; ++i)
            for (const PlyProperty& p : e.properties) {
                const int size = kPlyTypes[p.list ? p.countType : p.type].size;
                if (data.size() - at < std::uint64_t(size))
                    throw InputError(name + ": ends inside " + plainLine(e.name) + " " + std::to_string(i) + " of " +
                                     std::to_string(e.count));
                if (!p.list) {
                    at += std::uint64_t(size);
                    continue;
                }
                const std::uint64_t n = binaryListLength(
                    reinterpret_cast<const unsigned char*>(data.data() + at), p.countType, bigEndian);
                at += std::uint64_t(size);
                const std::uint64_t bytes = saturatingMulAdd(n, std::uint64_t(kPlyTypes[p.type].size), 0);
                if (bytes > data.size() - at) listTooLong(e, i, n);
                at += bytes;
            }
    }
}

// The number of nodes assimp makes of a glTF node graph (a node once per path
// from a root) and the depth of the hierarchy, which its readers recurse
// through; a cycle, which the 1.0 reader follows until the stack overflows
// (the 2.0 one reports it), is refused too. glTF 2.0 lists the nodes in an
// array and names children by index; 1.0 keeps them in an object and names
// children by key.
void checkGltfNodes(const Json& doc, const std::string& name) {
    const auto nodes = doc.find("nodes");
    if (nodes == doc.end() || !(nodes->is_array() || nodes->is_object())) return;
    const std::size_t n = nodes->size();
    std::unordered_map<std::string, std::size_t> byKey; // 1.0
    if (nodes->is_object()) {
        for (const auto& [key, node] : nodes->items())
            byKey.emplace(key, byKey.size());
    }
    // A node named by a child or scene list: by index (2.0) or key (1.0).
    auto nodeOf = [&](const Json& ref) -> std::optional<std::size_t> {
        if (nodes->is_array() && ref.is_number_unsigned() && ref.get<std::uint64_t>() < n)
            return ref.get<std::size_t>();
        if (nodes->is_object() && ref.is_string())
            if (const auto k = byKey.find(ref.get<std::string>()); k != byKey.end()) return k->second;
        return std::nullopt;
    };
    std::vector<std::vector<std::size_t>> children(n);
    std::vector<std::string> label(n); // for messages: the index, or the 1.0 key
    std::size_t i = 0;
    for (const auto& [key, node] : nodes->items()) {
        label[i] = plainLine(key);
        const auto c = node.is_object() ? node.find("children") : node.end();
        if (node.is_object() && c != node.end() && c->is_array())
            for (const Json& child : *c)
                if (const auto k = nodeOf(child)) children[i].push_back(*k);
        ++i;
    }
    // Iterative post-order DFS: expanded(v) = 1 + sum over children; height(v).
    enum : unsigned char { kNew, kOpen, kDone };
    std::vector<unsigned char> state(n, kNew);
    std::vector<std::uint64_t> expanded(n, 1);
    std::vector<std::size_t> height(n, 1);
    for (std::size_t root = 0; root < n; ++root) {
        if (state[root] != kNew) continue;
        std::vector<std::pair<std::size_t, std::size_t>> stack{{root, 0}}; // (node, next child)
        state[root] = kOpen;
        while (!stack.empty()) {
            auto& [v, next] = stack.back();
            if (next < children[v].size()) {
                const std::size_t c = children[v][next++];
                if (state[c] == kOpen)
                    throw InputError(name + ": its node hierarchy has a cycle (node " + label[c] +
                                     " is its own descendant)");
                if (state[c] == kNew) {
                    state[c] = kOpen;
                    stack.push_back({c, 0});
                }
                continue;
            }
            std::uint64_t total = 1;
            std::size_t h = 1;
            for (std::size_t c : children[v]) {
                total = std::min(total + expanded[c], kSaturated / 2);
                h = std::max(h, height[c] + 1);
            }
            expanded[v] = total;
            height[v] = h;
            state[v] = kDone;
            if (total > kMaxGltfNodes)
                throw InputError(name + ": its node hierarchy expands to more than " +
                                 std::to_string(kMaxGltfNodes) + " nodes (nodes listed by several parents)");
            if (h > kMaxGltfDepth)
                throw InputError(name + ": its node hierarchy is deeper than " + std::to_string(kMaxGltfDepth) +
                                 " levels");
            stack.pop_back();
        }
    }
    // A scene's root list may name one node many times, each a copy too
    // (500,000 roots of one node took 800 MB).
    const auto scenes = doc.find("scenes");
    if (scenes == doc.end() || !(scenes->is_array() || scenes->is_object())) return;
    for (const auto& [key, scene] : scenes->items()) {
        const auto roots = scene.is_object() ? scene.find("nodes") : scene.end();
        if (!scene.is_object() || roots == scene.end() || !roots->is_array()) continue;
        std::uint64_t total = 0;
        for (const Json& root : *roots) {
            if (const auto k = nodeOf(root)) total += expanded[*k];
            if (total > kMaxGltfNodes)
                throw InputError(name + ": its scene " + plainLine(key) + " expands to more than " +
                                 std::to_string(kMaxGltfNodes) + " nodes (nodes listed several times)");
        }
    }
}

// A glTF file's JSON, checked as assimp's readers will read it: rapidjson
// parses a copy up to its first NUL (text after one is never read) and
// takes string bytes as they come (invalid UTF-8 included), so the check
// stops at the NUL and reads every non-ASCII byte as '?' (which changes no
// structure: such bytes are only ever inside strings, or an error in both).
// JSON that does not parse, or repeats a key, is refused: the checks and the
// reader would not see the same document.
void checkGltf(std::string_view text, const std::string& name) {
    std::string_view json = text;
    if (text.substr(0, 4) == "glTF") { // GLB: 12-byte header, then the JSON chunk
        if (text.size() < 20) return;
        // The JSON's length, after the header (version 2: the first chunk's;
        // version 1: the scene's, then a format word, 0 for JSON). assimp's
        // glTF readers of both versions allocate and zero it before reading
        // (0xffffff00: 4.3 GB and 20 s for a file of 700 bytes).
        std::uint32_t length = 0, version = 0, format = 0;
        std::memcpy(&version, text.data() + 4, 4);
        std::memcpy(&length, text.data() + 12, 4);
        std::memcpy(&format, text.data() + 16, 4);
        if (length > text.size() - 20)
            throw InputError(fileTooSmall(name, "a JSON chunk of " + std::to_string(length) + " bytes", text.size()));
        if (text.substr(16, 4) != "JSON" && !(version == 1 && format == 0)) return;
        json = text.substr(20, length);
    }
    std::string ascii(json.substr(0, json.find('\0')));
    for (char& c : ascii)
        if (static_cast<unsigned char>(c) >= 0x80) c = '?';
    const Json doc = parseStrictJson(ascii, name);
    if (doc.is_object()) checkGltfNodes(doc, name);
}

// Where the first line starts as assimp's line reader (IOStreamBuffer::
// getNextLine) takes it, which is where its PLY importer reads the magic and
// then the header: a line end at the very start (\r, \n, \0 or \f) is
// skipped up to and including the next \n. nullopt: the file starts with a
// line end and has no \n, where that skip runs off the reader's buffer.
std::optional<std::size_t> assimpFirstLine(std::string_view text) {
    if (text.empty() || !(text[0] == '\r' || text[0] == '\n' || text[0] == '\0' || text[0] == '\f')) return 0;
    const std::size_t newline = text.find('\n');
    if (newline == text.npos) return std::nullopt;
    return newline + 1;
}

// Which checks apply. assimp picks the importer by extension only when one
// importer alone claims it (.obj, .off, .ply, .stl); otherwise (.gltf and
// .glb are claimed by two; other extensions never get here: loadMesh) it
// asks every importer whether it can read the content: a file that starts
// with "ply" is read as PLY, one with "off" near its start may be read as
// OFF.
void checkDeclaredSizes(const std::filesystem::path& file, const std::string& name) {
    std::error_code ec;
    const std::uint64_t size = std::filesystem::file_size(file, ec);
    if (ec) return;
    const std::string ext = lowercase(file.extension().string());
    const std::string head = readPrefix(file, 4096);
    std::string_view start = head;
    while (!start.empty() && isSpace(start.front()))
        start.remove_prefix(1);
    auto whole = [&] { return readPrefix(file, static_cast<std::size_t>(size)); };

    // assimp's OBJ and OFF readers take UTF-16 (with or without a byte-order
    // mark) as text with NULs in it and report only "no meshes".
    if ((ext == ".obj" || ext == ".off") &&
        (head.starts_with("\xff\xfe") || head.starts_with("\xfe\xff") || head.find('\0') != head.npos))
        throw InputError(name + ": is UTF-16 or binary, not text (" + lowercase(ext.substr(1)) +
                         " files are ASCII or UTF-8)");
    if (ext == ".obj") checkObjLines(whole(), name);

    // Two importers claim .gltf and .glb, so assimp sniffs their content and,
    // when neither takes it, offers it to every importer it has (a .gltf
    // holding "vertexarray" text sends it into its OpenGEX parser, which reads
    // past its buffer and then loops forever): what is not glTF stops here.
    if ((ext == ".gltf" && !start.starts_with("{")) || (ext == ".glb" && !head.starts_with("glTF")))
        throw InputError(name + ": is not glTF (" +
                         (ext == ".gltf" ? "a .gltf file is a JSON object" : "a .glb file starts with \"glTF\"") + ")");

    const bool byExtension = ext == ".obj" || ext == ".off" || ext == ".ply" || ext == ".stl";
    // The PLY magic where assimp reads it: after a leading line end ("\0\0\0\n"
    // then a header without end_header sent its reader into its endless
    // loop, found by fuzz_mesh); the header checks start there too.
    std::optional<std::size_t> plyStart = assimpFirstLine(head);
    std::string lead; // the whole file, where the skip reaches past the head
    if (head.size() < size && (!plyStart || *plyStart + 3 > head.size())) {
        lead = whole();
        plyStart = assimpFirstLine(lead);
    }
    const std::string_view magicAt = lead.empty() ? std::string_view(head) : std::string_view(lead);
    const bool plyClaim = byExtension ? ext == ".ply" : lowercase(head.substr(0, 200)).find("ply") != std::string::npos;
    if (!plyStart && plyClaim) throw InputError(name + ": starts with a line end and has no newline (not PLY)");
    const bool plyMagic = // assimp's check ignores case
        plyStart && lowercase(std::string(magicAt.substr(std::min(*plyStart, magicAt.size()), 3))) == "ply";
    const bool ply = byExtension ? ext == ".ply" : plyMagic;
    const bool off = byExtension ? ext == ".off"
                                 : lowercase(head.substr(0, 200)).find("off") != std::string::npos;
    // A glTF file's "byteOffset" holds "off": that says nothing against
    // glTF (a .gltf listing its buffer views first escaped the node checks
    // and took 15 GB).
    if (ext == ".gltf" || ext == ".glb" || (!ply && (start.starts_with("{") || head.starts_with("glTF"))))
        checkGltf(whole(), name);
    if (ply && plyMagic) checkPly(lead.empty() ? whole() : lead, *plyStart, name);
    if (off) checkOff(whole(), name);
}

// assimp's OBJ importer gives every face corner a vertex of its own (it
// keeps no `v` index), so a closed OBJ mesh of N triangles arrives with 3N
// vertices, about six times as many as the file has. The referenced
// vertices that are equal bit for bit in position and normal become one
// again, in the order the faces first use them: the passes that work per
// vertex (the compute vertex pass's projection and Gouraud lighting, the
// raster backend's vertex shader) do that much less, and every triangle's
// corners keep their exact values, so no pixel changes. (assimp's
// aiProcess_JoinIdenticalVertices would merge vertices within an epsilon.)
void weldIdenticalVertices(MeshPart& part) {
    using Key = std::array<std::uint32_t, 6>;
    struct KeyHash {
        std::size_t operator()(const Key& k) const {
            std::uint64_t h = 0xcbf29ce484222325ull;
            for (std::uint32_t w : k) h = (h ^ w) * 0x100000001b3ull;
            return std::size_t(h ^ (h >> 29));
        }
    };
    const bool normals = !part.normals.empty();
    std::unordered_map<Key, std::uint32_t, KeyHash> index;
    index.reserve(part.triangles.size() * 3 / 4);
    std::vector<std::uint32_t> remap(part.positions.size(), UINT32_MAX);
    MeshPart welded;
    auto vertex = [&](std::uint32_t v) {
        if (remap[v] != UINT32_MAX) return remap[v];
        const glm::vec3 p = part.positions[v], n = normals ? part.normals[v] : glm::vec3(0.0f);
        const Key key = {std::bit_cast<std::uint32_t>(p.x), std::bit_cast<std::uint32_t>(p.y),
                         std::bit_cast<std::uint32_t>(p.z), std::bit_cast<std::uint32_t>(n.x),
                         std::bit_cast<std::uint32_t>(n.y), std::bit_cast<std::uint32_t>(n.z)};
        auto [it, fresh] = index.try_emplace(key, std::uint32_t(welded.positions.size()));
        if (fresh) {
            welded.positions.push_back(p);
            if (normals) welded.normals.push_back(n);
        }
        return remap[v] = it->second;
    };
    welded.triangles.reserve(part.triangles.size());
    for (const glm::uvec3& t : part.triangles) welded.triangles.emplace_back(vertex(t.x), vertex(t.y), vertex(t.z));
    part.positions = std::move(welded.positions);
    part.normals = std::move(welded.normals);
    part.triangles = std::move(welded.triangles);
}

// The files assimp opens besides the mesh (an OBJ's MTL, a glTF's buffers)
// are refused, as if missing, unless regular: a FIFO named by `mtllib`
// blocked the load forever, and a device never ends.
class RegularFilesOnly : public Assimp::DefaultIOSystem {
  public:
    bool Exists(const char* file) const override {
        std::error_code ec;
        return std::filesystem::is_regular_file(file, ec) && Assimp::DefaultIOSystem::Exists(file);
    }
    Assimp::IOStream* Open(const char* file, const char* mode) override {
        std::error_code ec;
        if (!std::filesystem::is_regular_file(file, ec)) return nullptr;
        return Assimp::DefaultIOSystem::Open(file, mode);
    }
};

// The mesh formats vkshade reads, by extension, and so the assimp importers
// it keeps (Wavefront OBJ, OFF, PLY, STL, glTF 1.0 and 2.0): the checks
// above are written for them, and they are tested and fuzzed. assimp's
// forty-odd others are not: test models of FBX, ASE, COB, 3MF and Collada
// (.zae) with a few bytes changed crashed the process (SIGSEGV, or an abort
// on an assertion or an uncaught exception).
constexpr std::string_view kMeshExtensions[] = {".obj", ".off", ".ply", ".stl", ".gltf", ".glb"};
constexpr const char* kMeshExtensionList = ".obj, .off, .ply, .stl, .gltf and .glb";

bool meshExtension(std::string_view ext) {
    return std::ranges::find(kMeshExtensions, ext) != std::end(kMeshExtensions);
}

// Removes (and deletes) every importer that reads none of kMeshExtensions.
// Where no importer claims a file by its extension (a .gltf that neither
// glTF importer takes), assimp offers it to each importer that finds its
// own keywords in the text: a valid JSON .gltf with "MD5Version" or
// "*3DSMAX_ASCIIEXPORT" in a string went to the MD5 or ASE importer.
void keepMeshImporters(Assimp::Importer& importer) {
    std::vector<Assimp::BaseImporter*> others;
    for (std::size_t i = 0; i < importer.GetImporterCount(); ++i) {
        const aiImporterDesc* desc = importer.GetImporterInfo(i);
        bool reads = false;
        std::istringstream extensions(desc && desc->mFileExtensions ? desc->mFileExtensions : "");
        for (std::string ext; extensions >> ext;)
            reads = reads || meshExtension(lowercase(ext.insert(0, 1, '.')));
        if (!reads) others.push_back(importer.GetImporter(i));
    }
    for (Assimp::BaseImporter* other : others) {
        importer.UnregisterLoader(other); // which leaves it to the caller
        delete other;
    }
}

} // namespace

Mesh loadMesh(const std::filesystem::path& file) {
    const std::string name = file.string();
    std::error_code ec;
    if (!std::filesystem::exists(file, ec)) throw InputError(name + ": no such file");
    if (std::filesystem::is_directory(file, ec)) throw InputError(name + ": is a directory");
    // A FIFO or a device would block or never end.
    if (!std::filesystem::is_regular_file(file, ec)) throw InputError(name + ": not a regular file");
    const std::string ext = lowercase(file.extension().string());
    if (!meshExtension(ext))
        throw InputError(name + ": unsupported mesh format " +
                         (ext.empty() ? std::string("(no file extension)") : "'" + plainLine(ext) + "'") +
                         "; vkshade reads " + kMeshExtensionList);

    Assimp::Importer importer;
    importer.SetIOHandler(new RegularFilesOnly); // the importer owns it
    keepMeshImporters(importer);
    checkDeclaredSizes(file, name);
    const aiScene* scene = importer.ReadFile(name, aiProcess_ValidateDataStructure);
    // Only a .gltf or .glb meets no importer (the others are claimed by
    // their extension): both glTF importers refused its content.
    if (!scene && std::string_view(importer.GetErrorString()).starts_with("No suitable reader found"))
        throw InputError(name + ": is not glTF that assimp reads (neither its glTF 1.0 nor its 2.0 importer "
                                "takes it)");
    if (!scene) throw InputError(plainLine(name + ": " + importer.GetErrorString()));
    // assimp 5.2's triangulation asserts, aborting the process, when a mesh's
    // mPrimitiveTypes claims polygons that its faces do not have (as some
    // malformed PLY files make it), or is 0 because every face is empty: the
    // flags are set from the faces first, an empty face counting as a point
    // (it is skipped like one below).
    for (unsigned mi = 0; mi < scene->mNumMeshes; ++mi) {
        aiMesh& am = *scene->mMeshes[mi]; // the importer's scene, not yet post-processed
        unsigned types = 0;
        for (unsigned f = 0; f < am.mNumFaces; ++f) {
            const unsigned n = am.mFaces[f].mNumIndices;
            types |= n <= 1   ? aiPrimitiveType_POINT
                     : n == 2 ? aiPrimitiveType_LINE
                     : n == 3 ? aiPrimitiveType_TRIANGLE
                              : aiPrimitiveType_POLYGON;
        }
        am.mPrimitiveTypes = types;
    }
    scene = importer.ApplyPostProcessing(kTriangulate);
    if (!scene) throw InputError(plainLine(name + ": " + importer.GetErrorString()));

    const std::vector<glm::dmat4> transforms = meshTransforms(*scene);
    Mesh out;
    std::size_t triangleCount = 0;
    for (unsigned mi = 0; mi < scene->mNumMeshes; ++mi) {
        const aiMesh& am = *scene->mMeshes[mi];
        const glm::dmat4& m = transforms[mi];
        const bool identity = m == glm::dmat4(1.0);
        const glm::dmat3 normalMatrix = glm::inverseTranspose(glm::dmat3(m));

        MeshPart part;
        part.positions.resize(am.mNumVertices);
        std::vector<bool> valid(am.mNumVertices);
        for (unsigned v = 0; v < am.mNumVertices; ++v) {
            const aiVector3D& a = am.mVertices[v];
            glm::vec3 p(a.x, a.y, a.z);
            if (!identity) p = glm::vec3(m * glm::dvec4(p, 1.0));
            valid[v] = finite(p);
            // Unreferenced once its faces are dropped; zero keeps the buffers finite.
            part.positions[v] = valid[v] ? p : glm::vec3(0.0f);
        }
        if (am.HasNormals()) {
            part.normals.resize(am.mNumVertices);
            for (unsigned v = 0; v < am.mNumVertices; ++v) {
                const aiVector3D& a = am.mNormals[v];
                glm::vec3 n(a.x, a.y, a.z);
                if (!identity) n = glm::vec3(normalMatrix * glm::dvec3(n));
                part.normals[v] = n;
            }
        }
        part.triangles.reserve(am.mNumFaces);
        for (unsigned f = 0; f < am.mNumFaces; ++f) {
            const aiFace& face = am.mFaces[f];
            bool ok = face.mNumIndices == 3;
            for (unsigned k = 0; ok && k < 3; ++k)
                ok = face.mIndices[k] < am.mNumVertices && valid[face.mIndices[k]];
            if (!ok) {
                ++out.skippedFaces;
                continue;
            }
            part.triangles.emplace_back(face.mIndices[0], face.mIndices[1], face.mIndices[2]);
        }
        if (part.triangles.empty()) continue;
        weldIdenticalVertices(part);
        part.material = meshMaterial(*scene, am.mMaterialIndex);
        triangleCount += part.triangles.size();
        out.parts.push_back(std::move(part));
    }
    if (triangleCount == 0)
        throw InputError(name + ": no triangles (" + std::to_string(out.skippedFaces) +
                         " points/lines skipped)");
    return out;
}

} // namespace vkshade

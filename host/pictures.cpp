#include "pictures.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <set>
#include <sstream>
#include <system_error>

#include <sys/wait.h>
#include <unistd.h>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <nlohmann/json.hpp>

#include "error.h"
#include "outputs.h"

namespace vkshade {
namespace {

namespace fs = std::filesystem;

constexpr const char* kFont = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
constexpr float kStripLevel = 0.02f; // linear grey of the label strips (sRGB ~40)
constexpr float kTextLevel = 1.0f;
constexpr int kMaxColumns = 1024;
// Line colours of the four models, as `bench --plot` draws them.
constexpr std::array<const char*, 4> kColors = {"#1b9e77", "#d95f02", "#7570b3", "#e7298a"};

// A non-negative decimal integer, or nullopt.
std::optional<long> parseInteger(const std::string& s) {
    if (s.empty() || s.size() > 9 ||
        !std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c); }))
        return std::nullopt;
    return std::stol(s);
}

Backend backendOf(const std::string& s) {
    auto b = parseBackend(s);
    if (!b) throw InputError("--backend: expected compute or raster, got '" + s + "'");
    return *b;
}

std::string lowerExtension(const fs::path& file) {
    std::string ext = file.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    return ext;
}

// The scene with the command line's --size applied, its geometry, and a
// renderer holding it (uploaded once for every model).
struct Setup {
    Scene scene;
    Geometry geometry;
    std::unique_ptr<Renderer> renderer;
};

void startRenderer(Setup& s, Backend backend, const std::string& device, std::ostream& err) {
    s.geometry = loadGeometry(s.scene);
    for (const std::string& w : s.geometry.warnings)
        err << "vkshade: warning: " << w << "\n";
    RendererOptions options;
    options.backend = backend;
    options.device = device;
    s.renderer = std::make_unique<Renderer>(options);
    s.renderer->upload(s.geometry);
}

// Renders the scene in one model; the GPU frame time goes to *frameMs when asked.
Image renderModel(Setup& s, Shading model, std::optional<double>* frameMs = nullptr) {
    Image image = s.renderer->render(frameFromScene(s.scene, s.geometry, model));
    std::vector<std::string> messages = s.renderer->takeValidationMessages();
    if (!messages.empty())
        throw RenderError(std::to_string(messages.size()) +
                          " Vulkan validation messages, the first: " + messages.front());
    if (frameMs)
        for (const PassTime& p : s.renderer->stats().passes)
            if (p.name == "frame") *frameMs = p.ms;
    return image;
}

// Whether window x lies in one of the row's covered spans (ends included).
bool coveredAt(const RowGeometry& row, double x) {
    return std::any_of(row.covered.begin(), row.covered.end(),
                       [&](const std::pair<double, double>& s) { return s.first <= x && x <= s.second; });
}

} // namespace

std::vector<Shading> parseModelList(const std::string& list) {
    std::vector<Shading> models;
    if (list.empty()) throw InputError("--shading: empty list of models");
    for (const std::string& item : splitList(list)) {
        if (item.empty()) throw InputError("--shading: empty model in the list '" + list + "'");
        auto m = parseShading(item);
        if (!m)
            throw InputError("--shading: unknown model '" + item + "' (expected " + shadingChoices() + ")");
        if (std::find(models.begin(), models.end(), *m) != models.end())
            throw InputError("--shading: '" + item + "' is given twice");
        models.push_back(*m);
    }
    return models;
}

// ---- the compare grid ------------------------------------------------------

const char* labelFont() {
    return kFont;
}

int labelStripHeight(int panelWidth) {
    const int fontSize = std::clamp(panelWidth / 16, 12, 48);
    return fontSize * 3 / 2;
}

GridLayout gridLayout(int count, int columns, int panelWidth, int panelHeight) {
    GridLayout g;
    g.columns = std::clamp(columns, 1, std::max(count, 1));
    g.rows = (std::max(count, 1) + g.columns - 1) / g.columns;
    g.panelWidth = panelWidth;
    g.panelHeight = panelHeight;
    g.stripHeight = labelStripHeight(panelWidth);
    return g;
}

Image composeGrid(std::span<const Panel> panels, int columns) {
    if (panels.empty()) throw std::invalid_argument("composeGrid: no panels");
    const int w = panels.front().image.width, h = panels.front().image.height;
    for (const Panel& p : panels)
        if (p.image.width != w || p.image.height != h || p.image.pixels.size() != std::size_t(w) * h)
            throw std::invalid_argument("composeGrid: panels of different sizes");
    const GridLayout g = gridLayout(int(panels.size()), columns, w, h);

    Image grid;
    grid.width = g.width();
    grid.height = g.height();
    grid.pixels.assign(std::size_t(grid.width) * grid.height, glm::vec4(glm::vec3(kStripLevel), 1.0f));

    const int fontSize = std::clamp(w / 16, 12, 48);
    const float text[3] = {kTextLevel, kTextLevel, kTextLevel};
    const float strip[3] = {kStripLevel, kStripLevel, kStripLevel};
    std::vector<float> stripPixels(std::size_t(w) * g.stripHeight * 3);
    for (std::size_t i = 0; i < panels.size(); ++i) {
        const glm::ivec2 o = g.panelOrigin(int(i));
        for (int y = 0; y < h; ++y)
            std::copy_n(&panels[i].image.at(0, y), w, &grid.at(o.x, o.y + y));

        OIIO::ImageBuf label(OIIO::ImageSpec(w, g.stripHeight, 3, OIIO::TypeDesc::FLOAT));
        OIIO::ImageBufAlgo::fill(label, strip);
        if (!OIIO::ImageBufAlgo::render_text(label, w / 2, g.stripHeight / 2, panels[i].label, fontSize,
                                             kFont, text, OIIO::ImageBufAlgo::TextAlignX::Center,
                                             OIIO::ImageBufAlgo::TextAlignY::Center)) {
            std::string why = label.geterror();
            std::replace(why.begin(), why.end(), '\n', ' ');
            throw RenderError(std::string("cannot draw the labels with the font ") + kFont + ": " + why);
        }
        label.get_pixels(OIIO::ROI(0, w, 0, g.stripHeight), OIIO::TypeDesc::FLOAT, stripPixels.data());
        for (int y = 0; y < g.stripHeight; ++y)
            for (int x = 0; x < w; ++x) {
                const float* p = &stripPixels[(std::size_t(y) * w + x) * 3];
                grid.at(o.x + x, o.y - g.stripHeight + y) = {p[0], p[1], p[2], 1.0f};
            }
    }
    return grid;
}

// ---- the row profile -------------------------------------------------------

double luminance(glm::vec4 c) {
    return 0.2126 * double(c.r) + 0.7152 * double(c.g) + 0.0722 * double(c.b);
}

std::vector<double> rowLuminance(const Image& image, int row) {
    if (row < 0 || row >= image.height) throw std::out_of_range("rowLuminance: row outside the image");
    std::vector<double> l(image.width);
    for (int x = 0; x < image.width; ++x)
        l[x] = luminance(image.at(x, row));
    return l;
}

RowGeometry rowGeometry(const FrameParams& frame, const Geometry& geometry, int row) {
    const glm::dmat4 pv = glm::dmat4(projectionMatrix(frame.camera, frame.width, frame.height)) *
                          glm::dmat4(viewMatrix(frame.camera));
    const double ys = row + 0.5;
    RowGeometry out;
    std::vector<glm::dvec4> poly, next;
    std::vector<glm::dvec2> win;
    for (const glm::uvec4& t : geometry.triangles) {
        poly.clear();
        for (int k = 0; k < 3; ++k)
            poly.push_back(pv * glm::dvec4(glm::dvec3(geometry.positions[t[k]]), 1.0));
        // Sutherland-Hodgman against the near (z >= 0) and far (z <= w) planes of Vulkan clip space.
        for (int plane = 0; plane < 2 && !poly.empty(); ++plane) {
            auto d = [&](const glm::dvec4& v) { return plane == 0 ? v.z : v.w - v.z; };
            next.clear();
            for (std::size_t i = 0; i < poly.size(); ++i) {
                const glm::dvec4 &a = poly[i], &b = poly[(i + 1) % poly.size()];
                const double da = d(a), db = d(b);
                if (da >= 0) next.push_back(a);
                if ((da >= 0) != (db >= 0)) next.push_back(a + (b - a) * (da / (da - db)));
            }
            poly.swap(next);
        }
        if (poly.size() < 3) continue;
        win.clear();
        for (const glm::dvec4& v : poly)
            win.push_back({(v.x / v.w + 1.0) * 0.5 * frame.width, (v.y / v.w + 1.0) * 0.5 * frame.height});
        // Vulkan's signed area: positive for a polygon the viewer sees counter-clockwise (front).
        double area = 0.0;
        for (std::size_t i = 0; i < win.size(); ++i) {
            const glm::dvec2 &a = win[i], &b = win[(i + 1) % win.size()];
            area -= 0.5 * (a.x * b.y - b.x * a.y);
        }
        if (area == 0.0 || (frame.cull == Cull::Back && area < 0.0)) continue;
        double lo = INFINITY, hi = -INFINITY;
        for (std::size_t i = 0; i < win.size(); ++i) {
            const glm::dvec2 &a = win[i], &b = win[(i + 1) % win.size()];
            if (!((a.y <= ys && ys < b.y) || (b.y <= ys && ys < a.y)))
                continue; // half-open: horizontal edges never
            const double x = a.x + (b.x - a.x) * (ys - a.y) / (b.y - a.y);
            lo = std::min(lo, x);
            hi = std::max(hi, x);
            if (x >= 0.0 && x <= frame.width) out.edges.push_back(x);
        }
        if (lo <= hi) out.covered.push_back({lo, hi});
    }
    std::sort(out.edges.begin(), out.edges.end());
    // A shared edge is met once per triangle: keep one crossing (within 1/1024 pixel).
    out.edges.erase(std::unique(out.edges.begin(), out.edges.end(),
                                [](double a, double b) { return std::abs(a - b) < 1.0 / 1024.0; }),
                    out.edges.end());
    std::sort(out.covered.begin(), out.covered.end());
    return out;
}

MachBands machBands(std::span<const double> l, const RowGeometry& row) {
    const int w = int(l.size());
    auto covered = [&](int x) { return coveredAt(row, x + 0.5); };
    auto s = [&](int x) { return l[x - 1] - 2.0 * l[x] + l[x + 1]; };
    std::set<int> pairs;
    for (double c : row.edges) {
        const int a = int(std::floor(c - 0.5));
        if (a - 1 < 0 || a + 2 > w - 1) continue;
        if (covered(a - 1) && covered(a) && covered(a + 1) && covered(a + 2)) pairs.insert(a);
    }
    MachBands m;
    for (int a : pairs)
        m.measure += std::abs(s(a)) + std::abs(s(a + 1));
    m.crossings = int(pairs.size());
    if (m.crossings) m.measure /= m.crossings;
    return m;
}

// ---- the commands ----------------------------------------------------------

int compareCommand(const CompareArgs& a, std::ostream& err) {
    Setup s;
    s.scene = loadScene(a.scene);
    const std::vector<Shading> models = parseModelList(a.shading);
    checkImagePath(a.output); // before the work, not after it
    int columns = int(models.size());
    if (!a.columns.empty()) {
        auto c = parseInteger(a.columns);
        if (!c || *c < 1 || *c > kMaxColumns)
            throw InputError("--columns: expected an integer from 1 to " + std::to_string(kMaxColumns) +
                             ", got '" + a.columns + "'");
        columns = int(*c);
    }
    if (!a.size.empty()) std::tie(s.scene.width, s.scene.height) = parseSize(a.size);
    if (a.wireframe) s.scene.wireframe = true;
    const Backend backend = backendOf(a.backend);
    std::error_code ec;
    if (!fs::is_regular_file(kFont, ec))
        throw std::runtime_error(std::string("the label font ") + kFont +
                                 " is missing (Debian: apt install fonts-dejavu-core)");

    startRenderer(s, backend, a.device, err);
    std::vector<Panel> panels;
    for (Shading m : models) {
        std::optional<double> ms;
        if (a.times)
            renderModel(s, m); // lavapipe compiles a pipeline at its first dispatch: time the second frame
        Panel p{renderModel(s, m, a.times ? &ms : nullptr), toString(m)};
        if (a.times) p.label += ms ? "  " + format("%.2f", *ms) + " ms" : std::string("  (no GPU timer)");
        panels.push_back(std::move(p));
    }
    writeImage(composeGrid(panels, columns), a.output);
    return 0;
}

int profileCommand(const ProfileArgs& a, std::ostream& err) {
    Setup s;
    s.scene = loadScene(a.scene);
    const std::vector<Shading> models = parseModelList(a.shading);
    if (!a.size.empty()) std::tie(s.scene.width, s.scene.height) = parseSize(a.size);
    auto row = parseInteger(a.row);
    if (a.row.empty()) throw InputError("--row: required");
    if (!row || *row >= s.scene.height)
        throw InputError("--row: expected an image row from 0 to " + std::to_string(s.scene.height - 1) +
                         " (the image is " + std::to_string(s.scene.height) + " rows high), got '" + a.row +
                         "'");
    if (lowerExtension(a.output) != ".png")
        throw InputError("-o: expected a .png file, got '" + a.output + "'");
    checkOutputFolder("-o", a.output);
    if (!a.json.empty()) checkOutputFolder("--json", a.json);
    const Backend backend = backendOf(a.backend);
    const std::string gnuplot = findOnPath("gnuplot");
    if (gnuplot.empty())
        throw std::runtime_error(
            "profile plots with gnuplot, which is not on PATH (Debian: apt install gnuplot-nox)");

    startRenderer(s, backend, a.device, err);
    const int y = int(*row);
    const RowGeometry geo = rowGeometry(frameFromScene(s.scene, s.geometry), s.geometry, y);
    nlohmann::ordered_json json = {{"scene", a.scene},
                                   {"row", y},
                                   {"width", s.scene.width},
                                   {"height", s.scene.height},
                                   {"backend", toString(backend)},
                                   {"edges", geo.edges},
                                   {"models", nlohmann::ordered_json::array()}};
    std::ostringstream data;
    data.precision(10);
    std::string plotL, plotD;
    std::vector<double> slopes; // |L[x+1] - L[x]| inside the covered spans, to scale the slope panel
    auto covered = [&](double x) { return coveredAt(geo, x); };
    for (std::size_t i = 0; i < models.size(); ++i) {
        const std::vector<double> l = rowLuminance(renderModel(s, models[i]), y);
        for (std::size_t x = 0; x + 1 < l.size(); ++x)
            if (covered(x + 0.5) && covered(x + 1.5)) slopes.push_back(std::abs(l[x + 1] - l[x]));
        const MachBands mb = machBands(l, geo);
        json["models"].push_back({{"model", toString(models[i])},
                                  {"mach_band", mb.measure},
                                  {"mach_band_crossings", mb.crossings},
                                  {"luminance", l}});
        // Luminance at pixel centres x + 0.5; the first difference L[x+1] - L[x] between them, at x + 1.
        data << "$l" << i << " << EOD\n";
        for (std::size_t x = 0; x < l.size(); ++x)
            data << x + 0.5 << " " << l[x] << "\n";
        data << "EOD\n$d" << i << " << EOD\n";
        for (std::size_t x = 0; x + 1 < l.size(); ++x)
            data << x + 1.0 << " " << l[x + 1] - l[x] << "\n";
        data << "EOD\n";
        const std::string style = " with lines lw 2 lc rgb '" + std::string(kColors[std::size_t(models[i])]) +
                                  "' title " + gnuplotQuote(toString(models[i]));
        plotL += (i ? ", " : "plot ") + ("$l" + std::to_string(i)) + " using 1:2" + style;
        plotD += (i ? ", " : "plot ") + ("$d" + std::to_string(i)) + " using 1:2" + style;
    }

    PendingFiles pending;
    const fs::path plotTmp = pending.add(a.output);
    std::ostringstream script;
    script << "set terminal pngcairo size 1000,700 noenhanced font 'sans,10'\n"
           << "set output " << gnuplotQuote(plotTmp.string()) << "\n"
           << data.str() << "set multiplot layout 2,1 title "
           << gnuplotQuote(fs::path(a.scene).filename().string() + ", row " + std::to_string(y) + " of " +
                           std::to_string(s.scene.width) + "x" + std::to_string(s.scene.height) +
                           " (dashed: projected triangle edges the row crosses, hidden ones included)")
           << "\nset grid\nset key outside right\nset xrange [0:" << s.scene.width << "]\n";
    for (double c : geo.edges)
        script << "set arrow from first " << c << ", graph 0 to first " << c
               << ", graph 1 nohead back lc rgb '#999999' dt 2\n";
    script << "set ylabel 'luminance (linear)'\nset title 'intensity along the row'\n"
           << plotL << "\nset xlabel 'window x (pixel x has its centre at x + 0.5)'\n"
           << "set ylabel 'L[x+1] - L[x]'\n";
    // Steps (silhouettes, facets) would flatten the slopes into a line: scale the panel to
    // twice the 90th percentile of the covered pixels' slopes and let the steps run off it.
    double range = 0.0;
    if (!slopes.empty()) {
        auto p90 = slopes.begin() + std::ptrdiff_t(slopes.size() * 9 / 10);
        std::nth_element(slopes.begin(), p90, slopes.end());
        range = 2.0 * *p90;
    }
    if (range > 0.0)
        script << "set yrange [" << -range << ":" << range << "]\n"
               << "set title 'first difference (slope); steps run off the scale'\n";
    else
        script << "set title 'first difference (slope)'\n";
    script << plotD << "\nunset multiplot\nset output\n";
    runGnuplot(gnuplot, script.str(), plotTmp, "-o");
    if (!a.json.empty()) {
        writeText(pending.add(a.json), json.dump(1) + "\n");
    }
    pending.commit();
    return 0;
}

} // namespace vkshade

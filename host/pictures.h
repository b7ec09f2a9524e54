// Pictures that teach: `vkshade compare` (one scene in several shading models,
// side by side, each panel labelled) and `vkshade profile` (the intensity
// along one image row, its first difference and the triangle edges the row
// crosses, where Gouraud's Mach bands live). Like the renderer these never
// print (except warnings to the given stream) or exit: errors are InputError
// (bad arguments or scene, exit 2) or RenderError / std::runtime_error
// (rendering or output failed, exit 1). Every output file appears whole or
// not at all (written to a temporary in the same folder, then renamed).
#pragma once

#include <iosfwd>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

#include "geometry.h"
#include "image.h"
#include "renderer.h"
#include "scene.h"

namespace vkshade {

// The arguments as typed on the command line; an empty string picks the default.
struct CompareArgs {
    std::string scene, output;
    std::string shading = "constant,flat,gouraud,phong"; // in the order given
    std::string columns;                                 // panels per row; default: all in one row
    std::string size;                                    // WIDTHxHEIGHT of each panel
    std::string backend = "compute";
    std::string device;
    bool times = false;     // add each panel's GPU frame time to its label
    bool wireframe = false; // the wireframe overlay on every panel
};

struct ProfileArgs {
    std::string scene, output, json;
    std::string row; // image row Y, 0 at the top (required)
    std::string shading = "constant,flat,gouraud,phong";
    std::string size;
    std::string backend = "compute";
    std::string device;
};

// "constant,phong" -> those models in that order. Throws InputError (naming
// --shading) for an empty list or item, an unknown model or a model given twice.
std::vector<Shading> parseModelList(const std::string& list);

// ---- the compare grid ------------------------------------------------------

// The TrueType font of the labels (Debian: fonts-dejavu-core).
const char* labelFont();

// Height in pixels of the label strip drawn above a panel of this width.
int labelStripHeight(int panelWidth);

// Panels left to right, `columns` to a row (clamped to [1, count]), rows top
// to bottom; each cell is a label strip with the panel's pixels below it.
struct GridLayout {
    int columns = 1, rows = 1;
    int panelWidth = 0, panelHeight = 0;
    int stripHeight = 0;
    int width() const { return columns * panelWidth; }
    int height() const { return rows * (stripHeight + panelHeight); }
    // Top-left pixel of panel i's rendered pixels in the grid.
    glm::ivec2 panelOrigin(int i) const {
        return {(i % columns) * panelWidth, (i / columns) * (stripHeight + panelHeight) + stripHeight};
    }
};

GridLayout gridLayout(int count, int columns, int panelWidth, int panelHeight);

struct Panel {
    Image image;
    std::string label;
};

// The grid of panels (all the same size, at least one): each panel's pixels
// copied unchanged, its label centred in the strip above it. Throws
// RenderError when the label font cannot be drawn.
Image composeGrid(std::span<const Panel> panels, int columns);

// ---- the row profile -------------------------------------------------------

// Rec. 709 luminance of a linear colour: 0.2126 R + 0.7152 G + 0.0722 B.
double luminance(glm::vec4 linear);

// The luminance of every pixel of image row `row`, left to right.
std::vector<double> rowLuminance(const Image& image, int row);

// Where the centre line of image row `row` (window y = row + 0.5) meets the
// frame's triangles, projected with the renderer's camera (scene.h's view and
// projection matrices, clipped by the near and far planes; with cull back,
// back-facing triangles are left out as the renderer leaves them out).
// Hidden triangles count too: this is geometry, not visibility.
struct RowGeometry {
    std::vector<double> edges; // window x of each edge crossing in [0, width], sorted, distinct
    std::vector<std::pair<double, double>> covered; // window-x spans of the row inside a triangle
};

RowGeometry rowGeometry(const FrameParams& frame, const Geometry& geometry, int row);

// The Mach-band measure (README "Pictures"): with L the row's luminance and
// S[x] = L[x-1] - 2 L[x] + L[x+1], each edge crossing at window x = c names
// the pixel pair a = floor(c - 0.5), a + 1 around it; a pair counts when
// pixels a-1 .. a+2 lie in the image and their centres are covered. The
// measure is the mean over the distinct counted pairs of |S[a]| + |S[a+1]|
// (the change of slope across the edge), 0 when no pair counts.
struct MachBands {
    double measure = 0.0;
    int crossings = 0; // counted pixel pairs
};

MachBands machBands(std::span<const double> luminance, const RowGeometry& row);

// ---- the commands ----------------------------------------------------------

// `vkshade compare`: returns the exit code (0); warnings go to `err`.
int compareCommand(const CompareArgs& args, std::ostream& err);

// `vkshade profile`: returns the exit code (0); warnings go to `err`.
int profileCommand(const ProfileArgs& args, std::ostream& err);

} // namespace vkshade

// The compute pipeline: vertex -> setup -> args -> clip -> args -> raster ->
// shade, with a 64-bit visibility buffer in between (see shaders/ for each
// pass; clip is the setup pass with clipping, over the triangles that need it).
#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "backend.h"
#include "check.h"
#include "program.h"
#include "timer.h"

#include "args.comp.h"
#include "bins.comp.h"
#include "bins_fused.comp.h"
#include "composite.comp.h"
#include "raster.comp.h"
#include "raster_fused.comp.h"
#include "setup.comp.h"
#include "planes.comp.h"
#include "shade.comp.h"
#include "peelargs.comp.h"
#include "tiles.comp.h"
#include "vertex.comp.h"

namespace vkshade {
namespace {

using namespace gpu;

constexpr std::array<vk::BindingType, kBindingCount> kBindingTypes = [] {
    std::array<vk::BindingType, kBindingCount> t{};
    t[kBindingFrame].type = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
    t[kBindingUniformLights].type = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
    const VkFormat two = VK_FORMAT_R32G32_UINT, four = VK_FORMAT_R32G32B32A32_UINT;
    for (auto [binding, format] : {std::pair{kBindingVisibilityTexels, two}, {kBindingTrianglesTexels, four},
                                   {kBindingItemsTexels, four}, {kBindingVertexOutTexels, four},
                                   {kBindingNormalsTexels, four}, {kBindingPositionsTexels, four},
                                   {kBindingFaceColorTexels, four},
                                   {kBindingTileListTexels, VK_FORMAT_R32_UINT},
                                   {kBindingCountersTexels, VK_FORMAT_R32_UINT}, {kBindingLightsTexels, four},
                                   {kBindingBinRecordsTexels, four}, {kBindingTileItemsTexels, VK_FORMAT_R32_UINT},
                                   {kBindingPlanesTexels, four}})
        t[binding] = {VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, format};
    return t;
}();

// The buffers the passes may read through texel views as well (config.h).
constexpr VkBufferUsageFlags kTexelReadUsage =
    VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT;

// Bytes of per-pixel intermediates: visibility (8), linear colour (16) and
// the list of pixels left to the homogeneous shade pass (4).
constexpr std::size_t kBytesPerPixel = 8 + 16 + 4;
// And with transparency: the accumulation (16) and two layers of keys (8 each).
constexpr std::size_t kTransparencyBytesPerPixel = 16 + 8 + 8;
// The work list grows to fit a frame's (triangle, tile) items, up to this many
// (8 bytes each) and what one storage buffer holds; beyond that a batch's
// triangles go through setup and raster in several ranges.
constexpr std::size_t kMaxWorkItems = std::size_t(1) << 28;
// A binned item's record (bins.comp): four uvec4 (bins_pass.h's kRecordTexels).
constexpr std::size_t kBinRecordBytes = 64;

// A range of one batch's triangles that goes through setup -> args -> raster
// with the work list to itself.
struct SetupRange {
    std::uint32_t batch;
    std::uint32_t first; // local to the batch
    std::uint32_t count;
};

// Appends r cut into `pieces` consecutive ranges of (nearly) equal length.
void splitRange(std::vector<SetupRange>& out, const SetupRange& r, std::size_t pieces) {
    if (r.count == 0) {
        out.push_back(r);
        return;
    }
    pieces = std::clamp<std::size_t>(pieces, 1, r.count);
    for (std::size_t k = 0; k < pieces; ++k) {
        std::uint32_t a = std::uint32_t(r.count * k / pieces), b = std::uint32_t(r.count * (k + 1) / pieces);
        if (b > a) out.push_back({r.batch, r.first + a, b - a});
    }
}

void computeBarrier(VkCommandBuffer cmd, VkAccessFlags srcAccess, VkPipelineStageFlags srcStage,
                    VkAccessFlags dstAccess, VkPipelineStageFlags dstStage) {
    VkMemoryBarrier b = {VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    b.srcAccessMask = srcAccess;
    b.dstAccessMask = dstAccess;
    vkCmdPipelineBarrier(cmd, srcStage, dstStage, 0, 1, &b, 0, nullptr, 0, nullptr);
}

void passBarrier(VkCommandBuffer cmd) {
    computeBarrier(cmd, VK_ACCESS_SHADER_WRITE_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                   VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT);
}

class ComputeBackend final : public BackendImpl {
public:
    ComputeBackend(vk::Context& ctx, const SplitOptions& split) : ctx_(ctx), split_(split) {
        VkCommandPoolCreateInfo poolInfo = {VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
        poolInfo.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
        poolInfo.queueFamilyIndex = ctx.queueFamily;
        try {
            VK_CHECK(vkCreateCommandPool(ctx.device, &poolInfo, nullptr, &pool_));
            vk::createPipelineLayout(layout_, ctx, kBindingTypes, VK_SHADER_STAGE_COMPUTE_BIT, sizeof(PassPush));
            vk::createComputeProgram(args_, ctx, layout_, kSpv_args_comp, 1, 1);
            createFastPhong(fastPhong_, ctx, layout_);
            // The raster passes. Constants 2-8 of bindings.h: any model
            // (unused), clipping, storage lights and lighting (unused); with
            // transparency, the peel passes' (constant 8), without and with
            // clipping. They read the storage buffers (constant 11 of
            // texels.h left off): they read once per work item, and texel
            // views measured no faster (full-screen raster pass at 1920x1080
            // 10.7 ms either way, at 3840x2160 49.3).
            // The fast path's opaque ones take a tile's only work item without
            // atomics (raster.comp's constant 12); the reference ones do not.
            auto makeRaster = [&](vk::Program& p, std::uint32_t clip, std::uint32_t which, std::uint32_t exclusive) {
                const std::uint32_t spec[] = {kFrameModelAny, clip, 1, kLightingAll, 0, 0, which, 0, 0, 0, exclusive};
                vk::createComputeProgram(p, ctx, layout_, kSpv_raster_comp, kGroupSize1D, 1, spec);
            };
            makeRaster(raster_, 0, kEveryTriangle, 0);
            makeRaster(rasterClipped_, 1, kEveryTriangle, 0);
            makeRaster(rasterExclusive_, 0, kEveryTriangle, 1);
            makeRaster(rasterExclusiveClipped_, 1, kEveryTriangle, 1);
            makeRaster(rasterPeel_, 0, kPeelTriangles, 0);
            makeRaster(rasterPeelClipped_, 1, kPeelTriangles, 0);
            vk::createComputeProgram(tiles_, ctx, layout_, kSpv_tiles_comp, kGroupSize1D, 1);
            vk::createComputeProgram(peelArgsPass_, ctx, layout_, kSpv_peelargs_comp, 1, 1);
            const std::uint32_t move[] = {kShadingConstant, 1, 1, 0, kShadeMoveKeys},
                                moveTiles[] = {kShadingConstant, 1, 1, 0, kShadeMoveKeysTiles};
            vk::createComputeProgram(moveKeys_, ctx, layout_, kSpv_shade_comp, kGroupSize2D, kGroupSize2D, move);
            vk::createComputeProgram(moveKeysTiles_, ctx, layout_, kSpv_shade_comp, kTileSize, kTileSize,
                                     moveTiles);
            vk::createComputeProgram(composite_, ctx, layout_, kSpv_composite_comp, kGroupSize2D, kGroupSize2D);
            vk::createTimer(timer_, ctx, 16);
            vk::createBuffer(frame_, ctx, sizeof(FrameGpu), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                             vk::MemoryUse::Device);
            createUniformLights(uniformLights_, ctx);
            vk::createBuffer(counters_, ctx, sizeof(Counters), kTexelReadUsage | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT,
                             vk::MemoryUse::Device);
        } catch (...) {
            destroy();
            throw;
        }
    }

    ~ComputeBackend() override { destroy(); }

    void upload(const Geometry& geometry) override {
        vkDeviceWaitIdle(ctx_.device);
        vk::destroyBuffer(clipList_, ctx_); // sized for the new ranges at the next frame
        vk::destroyBuffer(planes_, ctx_);   // the old geometry's, made again by a frame that needs them
        uploadGeometry(geometry_, ctx_, pool_, geometry, GeometryUse::Compute, split_.maxBatchTriangles);
        sizeFastPhong(fastPhong_, ctx_, geometry_.triangleCount);
        vk::allocateSets(layout_, ctx_, std::uint32_t(geometry_.batches.size()));
        ranges_.clear();
        for (std::uint32_t b = 0; b < geometry_.batches.size(); ++b)
            ranges_.push_back({b, 0, geometry_.batches[b].triangleCount});
        descriptorsDirty_ = true;
    }

    void timePasses(bool on) override { timer_.passes = on; }

    const vk::Buffer& renderToDevice(const FrameParams& f, FrameStats& stats) override {
        const bool transparent = hasTransparency(f), fastPhong = usesFastPhong(f);
        checkImageSize(ctx_, f.width, f.height, kBytesPerPixel + (transparent ? kTransparencyBytesPerPixel : 0));
        resizeFrame(f.width, f.height);
        if (transparent) ensureTransparency();
        ensureWork();
        if (binning()) {
            ensureRecords();
            ensureBinPrograms();
        }
        if (usesPlanes(frameModel(f), f.wireframe)) ensurePlanes();
        ensureClipList();
        limitRanges();
        growRangeCounts();
        setLights(f);

        FrameGpu frame = makeFrameGpu(f, vertexCount(), geometry_.triangleCount);
        backgroundColor_ = frame.background;
        std::vector<ItemGpu> items = makeItemsGpu(f, geometry_.itemCount);
        vk::uploadBuffer(ctx_, pool_, geometry_.items, items.data(), items.size() * sizeof(ItemGpu));
        stats.uploadedBytes = items.size() * sizeof(ItemGpu) + lightBytes_ + uniformLightBytes_;

        // Each setup range must fit its (triangle, tile) items into the work
        // list: when one overflows, grow the list to its count or, at the
        // limit, split the range, and render the frame again. The image does
        // not depend on the ranges (the depth test is order-independent).
        for (stats.attempts = 1;; ++stats.attempts) {
            frame.counts.w = std::uint32_t(workCapacity_);
            vk::uploadBuffer(ctx_, pool_, frame_, &frame, sizeof frame);
            stats.uploadedBytes += sizeof frame;
            if (transparent) ensurePeelLists(); // the ranges may have changed
            if (descriptorsDirty_) writeDescriptors();
            // After the descriptors: whether the passes may read texel views depends on them.
            const ModelPasses& passes =
                passesFor(frameModel(f), frameLighting(f), frameLightCount(f), f.wireframe, transparent,
                          frameInterpolation(f), framePositionalLights(f));
            const std::size_t bands = bandCount();
            vk::timerReserve(timer_, ctx_, timerMarks(bands, fastPhong, transparent));
            vk::submitOnce(ctx_, pool_, [&](VkCommandBuffer cmd) {
                if (fastPhong) {
                    vk::timerBegin(timer_, cmd);
                    recordFastPhong(cmd, ctx_, fastPhong_, layout_, geometry_, VK_SHADER_STAGE_COMPUTE_BIT,
                                    VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT);
                    vk::timerMark(timer_, cmd, "fastphong");
                }
                for (std::uint32_t band = 0; band < bands; ++band)
                    record(cmd, passes, band, f.wireframe, !fastPhong, transparent,
                           shadesPairs(frameModel(f), f.wireframe), rowSpans(),
                           fusesShading(frameModel(f), f.wireframe, transparent),
                           shadesBinnedTiles(frameModel(f), f.wireframe, transparent),
                           usesPlanes(frameModel(f), f.wireframe));
                vk::timerEnd(timer_, cmd);
            });
            // Per range, the most items any band or peel pass needed.
            const std::size_t peels = transparent ? 1 + kMaxTransparentLayers : 1;
            std::vector<std::uint32_t> all(peels * bands * ranges_.size()), counts(ranges_.size(), 0);
            vk::readBuffer(ctx_, pool_, rangeCounts_, all.data(), all.size() * sizeof(std::uint32_t));
            stats.workItems = 0;
            for (std::size_t i = 0; i < all.size(); ++i) {
                stats.workItems += all[i];
                counts[i % ranges_.size()] = std::max(counts[i % ranges_.size()], all[i]);
            }
            if (!refit(counts)) break;
        }

        for (const vk::PassTime& p : vk::timerRead(timer_, ctx_)) stats.passes.push_back({p.name, p.ms});
        stats.fastPhongTriangles = stats.fastPhongFallbacks = 0;
        if (fastPhong) readFastPhong(ctx_, pool_, fastPhong_, stats);
        stats.batches = geometry_.batches.size();
        stats.setupRanges = ranges_.size();
        stats.bands = bandCount();
        stats.shadePairs = shadesPairs(frameModel(f), f.wireframe);
        stats.rowSpans = rowSpans();
        stats.binning = binning();
        stats.backSkip = skipsBackRecords();
        stats.fusedShading = fusesShading(frameModel(f), f.wireframe, transparent);
        stats.fusedBinnedTiles = shadesBinnedTiles(frameModel(f), f.wireframe, transparent);
        stats.texelLoads = texelLoads();
        stats.planes = usesPlanes(frameModel(f), f.wireframe);
        stats.facetsPerPixel = facetsPerPixel(frameModel(f));
        stats.geometryBytes = geometry_.bytes;
        stats.intermediateBytes = geometry_.intermediateBytes + visibility_.size + work_.size + color_.size +
                                  counters_.size + rangeCounts_.size + frame_.size + lights_.size + clipList_.size +
                                  uniformLights_.size + image_.size + tileFlags_.size + tileItems_.size + binRecords_.size +
                                  tileList_.size + planes_.size +
                                  homogeneousList_.size +
                                  fastPhong_.buffer.size + accum_.size + layerKeys_.size + prevKeys_.size +
                                  transparentList_.size + peelState_.size + peelArgs_.size;
        stats.deviceBytes = stats.geometryBytes + stats.intermediateBytes;
        return bandCount() > 1 ? image_ : color_;
    }

private:
    // The passes that carry the shading models' code, for one frame model (bindings.h).
    struct ModelPasses {
        vk::Program vertex, setup, clip;
        vk::Program setupSpans; // the setup pass cutting rows to spans (kRowSpans, rowSpans)
        vk::Program setupBinning; // the setup pass drawing only the tiniest triangles in place (kBinning, binning)
        vk::Program shade[2]; // without and with the wireframe overlay (shade.comp's constant 7)
        vk::Program shadePairs[2]; // the same, two pixels per invocation (kShadeCoveredPairs)
        vk::Program layer[2]; // transparency: a peeled layer into the accumulation (kShadeLayer)
        vk::Program homogeneous[2]; // the pixels the covered-tile shade pass left (kShadeHomogeneous)
        vk::Program peelSetup, peelClip; // transparency: the setup and clip passes of the peel passes
        // The raster pass shading lone tiles (fusesShading): [binning][planes] (usesPlanes).
        vk::Program rasterFused[2][2];
        // The binned raster pass shading fresh tiles (fusesShading and binning), and binning's scatter
        // writing each record's colour for it: [skipsBackRecords].
        vk::Program binTilesFused[2];
        vk::Program binScatterFused[2];
        vk::Program planes;         // planes.comp (usesPlanes)
        vk::Program shadePlanes, shadePairsPlanes; // shade and shadePairs from the planes (usesPlanes)
    };

    // The shade pass over the covered tiles' covered pixels, the band filled
    // with the background before (the fast path), or over every pixel (the
    // reference, with the other specializations).
    bool shadeByTiles() const { return split_.specializeModels; }
    // Over tiles, a workgroup is one 16x16 tile; over every pixel, 8x8 pixels.
    std::uint32_t shadeGroupSize() const { return shadeByTiles() ? kTileSize : kGroupSize2D; }
    // Whether the covered-tile pass shades two pixels of a row per invocation
    // (kShadeCoveredPairs, 8x16 invocations a tile): for one model other than
    // Phong's, in frames of large enough triangles. Pairs pay where the two
    // pixels mostly show one triangle; measured on lavapipe (shade pass,
    // Gouraud, 1920x1080): the full-screen triangle 41 -> 33 ms, 1K triangles
    // (2,100 pixels each) 13.2 -> 11.6, 256K (8 each) 14.2 -> 15.7. With the
    // texel loads, alternated runs, shade pass minima: 16K triangles at
    // 1920x1080 (128 pixels each) constant 7.3 / 7.9 / 4.5 -> 5.5 / 5.8 / 3.6
    // ms, flat 7.1 / 7.0 / 4.4 -> 5.4 / 5.5 / 3.6, Gouraud 11.7 / 10.9 / 7.6
    // -> 10.4 / 7.2 / 7.3; the teapot at 3840x2160 (510 each) constant 9.3 ->
    // 6.7, Gouraud 15.2 -> 13.6. Below 64 pixels a triangle Gouraud gains
    // nothing (256K triangles at 3840x2160, 32 each: 30.1 / 28.6 -> 28.6 /
    // 28.8), constant shading still does down to 16 (there 17.7 / 17.3 ->
    // 14.5 / 13.5; 16K at 512x512, 16 each: 1.15 / 1.12 -> 0.90 / 0.86).
    // Phong stays at one pixel: 16K at 1920x1080 13.2 -> 21-23 ms in pairs,
    // and with the planes still 10.0 -> 14.6 (1K), 11.2 -> 16.3 (16K).
    // Gouraud from its planes (usesPlanes) is a few additions a pixel, and
    // pairs pay wherever the planes are used: 256K triangles at 3840x2160
    // (32 pixels each), shade pass 20.4 -> 16.4 ms (four alternated rounds).
    bool shadesPairs(std::uint32_t model, bool wireframe) const {
        if (!shadeByTiles() || model == kFrameModelAny || model == kShadingPhong || model == kShadingPhongFast)
            return false;
        const bool unlit = model == kShadingConstant || model == kShadingFlat;
        if (!unlit && usesPlanes(model, wireframe)) return true;
        return std::uint64_t(width_) * height_ >=
               std::uint64_t(unlit ? kPairMinPixelsPerTriangleUnlit : kPairMinPixelsPerTriangle) *
                   geometry_.triangleCount;
    }

    // Whether the covered-tile shade pass takes Gouraud's and Phong's values
    // from each triangle's planes (planes.comp, shading.h's kPlanes), which a
    // pass before it computes per triangle, instead of deriving them from the
    // corners at every pixel: in the fast path, for one of those models
    // without the overlay, in frames of at least kPlaneMinPixelsPerTriangle
    // pixels a triangle (the planes cost 112 bytes a triangle, within one
    // storage buffer, and a pass over every triangle).
    bool usesPlanes(std::uint32_t model, bool wireframe) const {
        return shadeByTiles() && split_.planes && !wireframe && (model == kShadingGouraud || model == kShadingPhong) &&
               std::uint64_t(width_) * height_ >= std::uint64_t(kPlaneMinPixelsPerTriangle) * geometry_.triangleCount &&
               planesBytes() <= maxStorageBufferBytes(ctx_);
    }

    // Whether flat shading's facet colours are evaluated in the shade pass
    // where a pixel shows the facet (bindings.h's kFacetsPerPixel) instead of
    // for every triangle in the setup pass: in the fast path's frames of flat
    // shading with fewer than kFacetsPerPixelMaxPixelsPerTriangle pixels a
    // triangle (config.h), where most triangles cover no pixel.
    bool facetsPerPixel(std::uint32_t model) const {
        return shadeByTiles() && split_.facetsPerPixel && model == kShadingFlat &&
               std::uint64_t(width_) * height_ <
                   std::uint64_t(kFacetsPerPixelMaxPixelsPerTriangle) * geometry_.triangleCount;
    }

    // Whether the setup pass cuts each row of a triangle's bounds to the span
    // its edges allow (kRowSpans): for triangles of tens to hundreds of
    // pixels, whose bounds are about half outside them. Measured on lavapipe
    // (setup pass, constant shading): 16K triangles at 1920x1080 (128 pixels
    // each) 13.7 -> 11.1 ms, at 3840x2160 33 -> 27; 256K at 3840x2160 (32
    // each) 91.6/81.2 -> 75.2/76.7 and 16K at 512x512 (16 each) 4.0/4.7 ->
    // 3.8/3.7 (alternated runs); but 256K at 1920x1080 (8 each) 28 -> 30.5
    // and 1M 52 -> 61, and again no gain with texel loads (26.6-29.3 ->
    // 25.2-30.4; 1M at 3840x2160 122.7-125.7 -> 122.1-129.0): a span costs
    // as much as it saves in a row of a pixel or two. Those spans reached a
    // pixel or two beyond the edges each way; since they end at the edges
    // (kSpanSlack), 256K triangles at 3840x2160 take 90-94 ms, not 101-125,
    // and spans pay at 8 pixels a triangle too (from 4 on:
    // kRowSpanMinPixelsPerTriangle). Not in frames that bin, whose setup
    // pass draws only triangles of a few pixels in place.
    bool rowSpans() const {
        return shadeByTiles() && !binning() &&
               std::uint64_t(width_) * height_ >= std::uint64_t(kRowSpanMinPixelsPerTriangle) * geometry_.triangleCount;
    }

    // Whether every opaque triangle but the tiniest is cut into work items
    // (setup.comp's kBinning) and the items of unclipped triangles are binned per tile
    // (bins.comp) where tiles have several, instead of drawn in the setup
    // pass or walked one per invocation with atomics: in the fast path, for
    // frames of large triangles (config.h's kBinMinPixelsPerTriangle).
    // (A lone triangle's items have a tile each: nothing to bin.)
    bool binning() const {
        return shadeByTiles() && split_.binning && geometry_.triangleCount > 1 &&
               std::uint64_t(width_) * height_ >= std::uint64_t(kBinMinPixelsPerTriangle) * geometry_.triangleCount;
    }

    // Whether the binned raster pass walks front-facing records first and
    // leaves out the back-facing ones a row's keys already hide (bins_pass.h's
    // kBackSkip): in binning frames of at most kBackSkipMaxPixelsPerTriangle.
    bool skipsBackRecords() const {
        return binning() && split_.backSkip &&
               std::uint64_t(width_) * height_ <=
                   std::uint64_t(kBackSkipMaxPixelsPerTriangle) * geometry_.triangleCount;
    }

    // Whether the raster pass shades the lone items of fresh tiles itself
    // (raster_pass.h's kFusedShading) in this frame: in the fast path, for one
    // model whose colour needs nothing but the triangle (not the debug views
    // or fast Phong), where nothing reads the keys after the shade pass: one
    // setup range (a later range could cover the tile) and one band (a band
    // may start inside a tile, whose flag then covers two image tiles), no
    // transparency (the peel passes read the opaque keys) or wireframe.
    bool fusesShading(std::uint32_t model, bool wireframe, bool transparency) const {
        const bool shadedByTriangle = model == kShadingConstant || model == kShadingFlat || model == kShadingGouraud ||
                                      model == kShadingPhong;
        return shadeByTiles() && split_.fusedShading && shadedByTriangle && !wireframe && !transparency &&
               ranges_.size() == 1 && bandCount() == 1;
    }

    // Whether the binned raster pass shades the fresh tiles whose items are
    // all binned (bins_fused.comp), too, in a frame whose raster pass shades
    // lone tiles (fusesShading): for constant and flat shading, whose colour
    // is one read per record, and Gouraud from its planes. Measured on
    // lavapipe (1K triangles, three alternated runs, frame medians):
    // constant at 3840x2160 59.6-70.8 -> 52.2-58.1 ms, at 1920x1080
    // 19.6-26.2 -> 16.6-19.3; flat 60.3-65.7 -> 51.0-53.7 and 18.4-25.4 ->
    // 17.0-19.7. Gouraud and Phong shading there,
    // from each pixel's winning triangle once the keys were final, cost
    // more than in the shade pass (raster + shade passes, Gouraud at
    // 3840x2160 51-59 -> 58-68, Phong 99-113 -> 142-157): an invocation takes
    // a row of the tile, its 16 pixels in turn. Loading a row's triangle once
    // for its run of pixels (and Gouraud's edge crossings once) gained
    // nothing for constant shading, lost for flat, and left Gouraud slower.
    // Gouraud from its planes (usesPlanes) is taken there too, in frames of
    // at least kBinnedGouraudMinPixelsPerTriangle pixels a triangle
    // (config.h): the pass reads each record's planes and evaluates them at
    // the row's 16 pixels as it tests them, a few products a pixel and
    // record (three alternated rounds, frame medians: 1K triangles at
    // 1920x1080 8.9 -> 7.5 ms, at 3840x2160 32.1 -> 24.8; 16K at 3840x2160
    // 42.0 -> 37.5).
    bool shadesBinnedTiles(std::uint32_t model, bool wireframe, bool transparency) const {
        const bool gouraud = model == kShadingGouraud && usesPlanes(model, wireframe) &&
                             std::uint64_t(width_) * height_ >=
                                 std::uint64_t(kBinnedGouraudMinPixelsPerTriangle) * geometry_.triangleCount;
        return binning() && fusesShading(model, wireframe, transparency) &&
               (model == kShadingConstant || model == kShadingFlat || gouraud);
    }

    // Whether the passes read their hot inputs through the texel views
    // (texels.h): in the fast path, where every view covers its buffer
    // (maxTexelBufferElements); the reference passes read the storage buffers.
    bool texelLoads() const { return split_.specializeModels && split_.texelLoads && texelViewsWhole_; }

    // The shade passes' interpolation mode (shade.comp's constant 12): the
    // frame's in the fast path, either (read from the frame) in the reference.
    std::uint32_t frameInterpolation(const FrameParams& f) const {
        if (!split_.specializeModels) return kEitherInterpolation;
        return f.interpolation == Interpolation::Perspective ? kInterpolationPerspective : kInterpolationScreen;
    }

    // lights.h's constant 13: which lights of the unrolled loop are point or
    // spot lights, in the fast path; all bits (read from the light) otherwise.
    std::uint32_t framePositionalLights(const FrameParams& f) const {
        return split_.specializeModels ? positionalLights(f) : 0xffffffffu;
    }

    // The lighting features the frame uses, or all of them (the reference).
    std::uint32_t frameLighting(const FrameParams& f) const {
        return split_.specializeModels ? lightingFeatures(f) : kLightingAll;
    }

    // The light count the passes are specialized to (lights.h), or 0 (the
    // reference: a loop over the storage buffer's lights).
    std::uint32_t frameLightCount(const FrameParams& f) const {
        return split_.specializeModels ? unrolledLightCount(f) : 0u;
    }

    // The model every draw item of the frame has, or kFrameModelAny.
    std::uint32_t frameModel(const FrameParams& f) const {
        if (!split_.specializeModels || f.shading.empty()) return kFrameModelAny;
        for (Shading s : f.shading)
            if (s != f.shading.front()) return kFrameModelAny;
        return std::uint32_t(f.shading.front());
    }

    // Binning's passes (bins.comp, constant 12), made by the first frame that
    // bins: the scan, one workgroup; the scatter, an invocation per work item,
    // reading the storage buffers like the raster pass; the binned raster
    // pass, 16 invocations a tile, without and with texel loads (constant
    // 11), the scatter and the binned pass also with the back-record skip
    // (constant 19) once a frame takes it (skipsBackRecords); and the raster
    // pass over the items the scatter left unbinned (raster.comp's constant
    // 14; 13 is lights.h's, unused).
    void ensureBinPrograms() {
        auto makeBins = [&](vk::Program& p, std::uint32_t pass, std::uint32_t texels, std::uint32_t x,
                            std::uint32_t y = 1, std::uint32_t backSkip = 0) {
            const std::uint32_t spec[] = {kFrameModelAny, 0, 1, kLightingAll, 0, 0, kEveryTriangle, 0, 0, texels, pass};
            const std::pair<std::uint32_t, std::uint32_t> byId[] = {{19, backSkip}};
            vk::createComputeProgram(p, ctx_, layout_, kSpv_bins_comp, x, y, spec, byId);
        };
        if (!rasterBinned_.pipeline) {
            const std::uint32_t spec[] = {kFrameModelAny, 0, 1, kLightingAll, 0, 0, kEveryTriangle, 0, 0, 0, 1, 0, 1};
            vk::createComputeProgram(rasterBinned_, ctx_, layout_, kSpv_raster_comp, kGroupSize1D, 1, spec);
        }
        if (!binScan_.pipeline) makeBins(binScan_, 0, 0, 256);
        // Both loads (the texel views are known later, with the descriptors), the frame's walk.
        const std::uint32_t skip = skipsBackRecords() ? 1 : 0;
        if (!binScatter_[skip].pipeline) makeBins(binScatter_[skip], 1, 0, kGroupSize1D, 1, skip);
        for (std::uint32_t t : {0u, 1u})
            if (!binTiles_[t][skip].pipeline)
                makeBins(binTiles_[t][skip], 2, t, kTileSize, kBinnedTilesPerGroup, skip);
    }

    // Created on first use (each specialization is a pipeline compile), kept.
    // The lights come from the storage buffer (constant 4) in a loop of the
    // frame's count: on lavapipe 22.3 the uniform array read with a loop
    // index measured slower (each lane gathers). With 1 to kMaxUnrolledLights
    // lights (lightCount, constant 10) they come from the uniform array at
    // constant offsets instead, one scalar load each.
    // With transparency the setup and clip passes leave the transparent
    // triangles to the peel passes (constant 8 of bindings.h).
    const ModelPasses& passesFor(std::uint32_t model, std::uint32_t lighting, std::uint32_t lightCount, bool wireframe,
                                 bool transparency, std::uint32_t interpolation, std::uint32_t positional) {
        const bool fused = fusesShading(model, wireframe, transparency);
        const std::uint32_t t = texelLoads() ? 1u : 0u;
        const std::uint32_t facets = facetsPerPixel(model) ? 1u : 0u;
        ModelPasses& p =
            passes_[{transparency ? 1u : 0u, model, lighting, lightCount, t, interpolation, positional, facets}];
        // Every pass of these carries constant 18 (bindings.h's kFacetsPerPixel), used or not.
        const std::pair<std::uint32_t, std::uint32_t> facetsById[] = {{18, facets}};
        auto create = [&](vk::Program& program, const vk::Context& ctx, const vk::PipelineLayout& layout,
                          std::span<const std::uint32_t> spirv, std::uint32_t x, std::uint32_t y,
                          std::span<const std::uint32_t> spec) {
            vk::createComputeProgram(program, ctx, layout, spirv, x, y, spec, facetsById);
        };
        const std::uint32_t which = transparency ? kOpaqueTriangles : kEveryTriangle;
        const std::uint32_t storage = lightCount == 0 ? 1 : 0, n = lightCount;
        // Constants 2-11 of bindings.h, lights.h and texels.h (6 and 7 are
        // shade.comp's, unused here).
        // 12: setup.comp's kBinning; 13: the unrolled lights that are point
        // or spot lights (lights.h).
        const std::uint32_t spec[] = {model, 1, storage, lighting, 0, 0, which, 0, n, t, 0, positional};
        const std::uint32_t noClipping[] = {model, 0, storage, lighting, 0, 0, which, 0, n, t, 0, positional}; // the setup pass proper
        const std::uint32_t spans[] = {model, 0, storage, lighting, 0, 0, which, 1, n, t, 0, positional};
        const std::uint32_t binningSetup[] = {model, 0, storage, lighting, 0, 0, which, 0, n, t, 1, positional};
        const std::uint32_t peelSpec[] = {model, 1, storage, lighting, 0, 0, kPeelTriangles, 0, n, t};
        const std::uint32_t peelNoClipping[] = {model, 0, storage, lighting, 0, 0, kPeelTriangles, 0, n, t};
        if (transparency && !p.peelSetup.pipeline)
            create(p.peelSetup, ctx_, layout_, kSpv_setup_comp, kGroupSize1D, 1, peelNoClipping);
        if (transparency && !p.peelClip.pipeline)
            create(p.peelClip, ctx_, layout_, kSpv_setup_comp, kGroupSize1D, 1, peelSpec);
        // Constant 6 of shade.comp: the covered tiles only (the background is
        // copied in before), or every pixel for the reference passes.
        const std::uint32_t shadeSpec[] = {model,
                                           1,
                                           storage,
                                           lighting,
                                           shadeByTiles() ? kShadeCoveredTiles : kShadeEveryPixel,
                                           wireframe ? 1u : 0u,
                                           kEveryTriangle,
                                           0,
                                           n,
                                           t,
                                           interpolation,
                                           positional};
        if (!p.vertex.pipeline) create(p.vertex, ctx_, layout_, kSpv_vertex_comp, kGroupSize1D, 1, spec);
        if (!p.setup.pipeline)
            create(p.setup, ctx_, layout_, kSpv_setup_comp, kGroupSize1D, 1, noClipping);
        if (!p.clip.pipeline) create(p.clip, ctx_, layout_, kSpv_setup_comp, kGroupSize1D, 1, spec);
        if (rowSpans() && !p.setupSpans.pipeline)
            create(p.setupSpans, ctx_, layout_, kSpv_setup_comp, kGroupSize1D, 1, spans);
        if (binning() && !p.setupBinning.pipeline)
            create(p.setupBinning, ctx_, layout_, kSpv_setup_comp, kGroupSize1D, 1, binningSetup);
        if (!p.shade[wireframe].pipeline)
            create(p.shade[wireframe], ctx_, layout_, kSpv_shade_comp, shadeGroupSize(), shadeGroupSize(), shadeSpec);
        const std::uint32_t pairsSpec[] = {model, 1, storage, lighting, kShadeCoveredPairs, wireframe ? 1u : 0u,
                                           kEveryTriangle, 0, n, t, interpolation, positional};
        if (shadesPairs(model, wireframe) && !p.shadePairs[wireframe].pipeline)
            create(p.shadePairs[wireframe], ctx_, layout_, kSpv_shade_comp, kTileSize / 2, kTileSize, pairsSpec);
        // The planes pass and the shade passes that read its planes (14: kPlanes).
        if (usesPlanes(model, wireframe)) {
            if (!p.planes.pipeline)
                create(p.planes, ctx_, layout_, kSpv_planes_comp, kGroupSize1D, 1, shadeSpec);
            std::array<std::uint32_t, 13> planesSpec;
            std::copy(std::begin(shadeSpec), std::end(shadeSpec), planesSpec.begin());
            planesSpec[12] = 1;
            if (!shadesPairs(model, wireframe) && !p.shadePlanes.pipeline)
                create(p.shadePlanes, ctx_, layout_, kSpv_shade_comp, kTileSize, kTileSize, planesSpec);
            std::copy(std::begin(pairsSpec), std::end(pairsSpec), planesSpec.begin());
            if (shadesPairs(model, wireframe) && !p.shadePairsPlanes.pipeline)
                create(p.shadePairsPlanes, ctx_, layout_, kSpv_shade_comp, kTileSize / 2, kTileSize, planesSpec);
        }
        // Only models that interpolate can leave pixels to the homogeneous pass.
        const bool interpolates = model == kFrameModelAny || model == kShadingGouraud || model == kShadingPhong ||
                                  model == kShadingNormals || model == kShadingPhongFast;
        const std::uint32_t homogeneousSpec[] = {model, 1, storage, lighting, kShadeHomogeneous, wireframe ? 1u : 0u,
                                                 kEveryTriangle, 0, n, t, interpolation, positional};
        if (shadeByTiles() && interpolates && !p.homogeneous[wireframe].pipeline)
            create(p.homogeneous[wireframe], ctx_, layout_, kSpv_shade_comp, kGroupSize1D, 1, homogeneousSpec);
        const std::uint32_t layerSpec[] = {model, 1, storage, lighting, shadeByTiles() ? kShadeLayerTiles : kShadeLayer,
                                           wireframe ? 1u : 0u, kEveryTriangle, 0, n, t, interpolation, positional};
        if (transparency && !p.layer[wireframe].pipeline)
            create(p.layer[wireframe], ctx_, layout_, kSpv_shade_comp, shadeGroupSize(), shadeGroupSize(), layerSpec);
        // The raster pass that shades lone tiles: rasterExclusive_'s
        // constants (or rasterBinned_'s) with the model's, the lights', the
        // texel loads (its colour reads are per pixel), the interpolation
        // mode (15, 16) and the planes (17).
        const std::uint32_t binned = binning() ? 1u : 0u;
        const std::uint32_t planes = usesPlanes(model, wireframe) ? 1u : 0u;
        const std::uint32_t fusedSpec[] = {model, 0, storage, lighting, 0, 0, kEveryTriangle, 0, n, t, 1,
                                           positional, binned, 1, interpolation, planes};
        if (fused && !p.rasterFused[binned][planes].pipeline)
            create(p.rasterFused[binned][planes], ctx_, layout_, kSpv_raster_fused_comp, kGroupSize1D, 1, fusedSpec);
        // The binned raster pass that shades fresh tiles: binTiles_'s
        // constants with the same (12 is bins.comp's pass; 17 the planes,
        // Gouraud's there; 19 the back-record skip, as the frame takes it).
        const std::uint32_t binsFusedSpec[] = {model, 0, storage, lighting,   0, 0, kEveryTriangle, 0,
                                               n,     t, 2,       positional, 0, 1, interpolation, planes};
        const std::uint32_t skip = skipsBackRecords() ? 1 : 0;
        const std::pair<std::uint32_t, std::uint32_t> binsFusedById[] = {{18, facets}, {19, skip}};
        if (shadesBinnedTiles(model, wireframe, transparency) && !p.binTilesFused[skip].pipeline)
            vk::createComputeProgram(p.binTilesFused[skip], ctx_, layout_, kSpv_bins_fused_comp, kTileSize,
                                     kBinnedTilesPerGroup, binsFusedSpec, binsFusedById);
        std::array<std::uint32_t, std::size(binsFusedSpec)> scatterSpec;
        std::copy(std::begin(binsFusedSpec), std::end(binsFusedSpec), scatterSpec.begin());
        scatterSpec[10] = 1; // bins.comp's kBinScatter
        if (shadesBinnedTiles(model, wireframe, transparency) && !p.binScatterFused[skip].pipeline)
            vk::createComputeProgram(p.binScatterFused[skip], ctx_, layout_, kSpv_bins_fused_comp, kGroupSize1D,
                                     1, scatterSpec, binsFusedById);
        return p;
    }

    std::uint32_t vertexCount() const {
        std::uint32_t n = 0;
        for (const GpuBatch& b : geometry_.batches) n += b.vertexCount;
        return n;
    }

    // The most work items the list may hold: the device's storage buffer
    // range, the API cap, and never less than one triangle can make (every
    // tile of the image), so that a range of one triangle always fits.
    std::size_t maxWorkCapacity() const {
        std::size_t cap = std::min<std::uint64_t>(kMaxWorkItems, maxStorageBufferBytes(ctx_) / 8);
        if (split_.maxWorkItems > 0) cap = std::min<std::size_t>(cap, split_.maxWorkItems);
        return std::max(cap, imageTiles_);
    }

    // The work-item counter is 32 bits: a range may hold at most as many
    // triangles as can each cover every tile of the image without wrapping it.
    void limitRanges() {
        const std::size_t most = std::max<std::size_t>(1, 0xffffffffull / std::max<std::size_t>(imageTiles_, 1));
        if (std::all_of(ranges_.begin(), ranges_.end(), [&](const SetupRange& r) { return r.count <= most; })) return;
        std::vector<SetupRange> next;
        for (const SetupRange& r : ranges_) splitRange(next, r, (r.count + most - 1) / most);
        ranges_ = std::move(next);
    }

    // After a frame: false when every range fit; otherwise grows the list or
    // splits the ranges that overflowed (true: render again).
    // In a frame that bins, each item also takes a record or an entry of the
    // unbinned items' list (bins.comp), both in the record buffer.
    bool refit(const std::vector<std::uint32_t>& counts) {
        std::size_t peak = 0;
        for (std::uint32_t c : counts) peak = std::max<std::size_t>(peak, c);
        const std::size_t fits = binning() ? std::min(workCapacity_, recordCapacity_) : workCapacity_;
        if (peak <= fits) return false;
        if (peak > workCapacity_ && workCapacity_ < maxWorkCapacity()) {
            growWork(std::min(peak, maxWorkCapacity()));
            return true;
        }
        if (binning() && peak > recordCapacity_ && recordCapacity_ < maxRecordCapacity()) {
            growRecords(std::min(peak, maxRecordCapacity()));
            return true;
        }
        std::vector<SetupRange> next;
        for (std::size_t r = 0; r < ranges_.size(); ++r) {
            const SetupRange& range = ranges_[r];
            if (counts[r] <= fits) {
                next.push_back(range);
                continue;
            }
            if (range.count == 1)
                throw std::logic_error("one triangle made more work items than the image has tiles");
            // Pieces that each fit if the items spread evenly, with room to spare.
            splitRange(next, range, 2 * ((counts[r] + fits - 1) / fits));
        }
        ranges_ = std::move(next);
        growRangeCounts();
        return true;
    }

    // The push constants of the args pass and of the passes it dispatches:
    // push.count is the device's x limit of workgroups, and the row stride of
    // the indirect dispatches follows from it.
    PassPush indirectPush(std::uint32_t base, std::uint32_t bandFirst, std::uint32_t bandRows) const {
        const std::uint32_t maxGroupsX = ctx_.properties.limits.maxComputeWorkGroupCount[0];
        return {maxGroupsX, 0, maxGroupsX * kGroupSize1D, base, 0, bandFirst, bandRows};
    }

    // The args pass (indirect dispatches from the counters), visible to the indirect reads after it.
    void recordArgs(VkCommandBuffer cmd, const PassPush& push) {
        vkCmdPushConstants(cmd, layout_.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, args_.pipeline);
        vkCmdDispatch(cmd, 1, 1, 1);
        computeBarrier(cmd, VK_ACCESS_SHADER_WRITE_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                       VK_ACCESS_INDIRECT_COMMAND_READ_BIT | VK_ACCESS_SHADER_READ_BIT,
                       VK_PIPELINE_STAGE_DRAW_INDIRECT_BIT | VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT);
    }

    // Binds p and dispatches it over `invocations` invocations with the push constants.
    void run1D(VkCommandBuffer cmd, const vk::Program& p, PassPush push, std::uint64_t invocations) {
        vk::Groups1D groups = vk::groups1D(ctx_, p, invocations);
        push.stride = groups.stride;
        vkCmdPushConstants(cmd, layout_.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, p.pipeline);
        vk::dispatch1D(cmd, groups);
    }

    // The passes that rasterize a setup range: the opaque ones, or a peel pass's.
    struct RangePrograms {
        const vk::Program *setup, *clip, *raster, *rasterClipped;
        bool indirectSetup = false;            // the setup dispatch comes from peelArgs_ (the peel passes)
        const vk::Program* binTiles = nullptr; // the items of tiles with several go through bins.comp (this
                                               // binned raster pass) before `raster`
        const vk::Program* binScatter = nullptr; // binning's scatter (with binTiles)
    };

    // Setup, clip, args and raster over range r (its batch's set bound), then
    // the range's item count into rangeCounts_[slot] (refit reads the most of
    // every slot of a range) and the counters emptied for the next range.
    // flags: the passes' push.flags (kFirstLayer).
    void rasterizeRange(VkCommandBuffer cmd, const RangePrograms& p, std::size_t r, std::size_t slot,
                        std::uint32_t flags, std::uint32_t bandFirst, std::uint32_t bandRows) {
        const SetupRange& range = ranges_[r];
        const GpuBatch& batch = geometry_.batches[range.batch];
        const PassPush setupPush = {range.count, range.first, 0, batch.firstTriangle, flags, bandFirst, bandRows,
                                    std::uint32_t(r)};
        if (p.indirectSetup) {
            PassPush push = setupPush;
            push.stride = ctx_.properties.limits.maxComputeWorkGroupCount[0] * kGroupSize1D; // as peelargs.comp folds
            vkCmdPushConstants(cmd, layout_.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
            vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, p.setup->pipeline);
            vkCmdDispatchIndirect(cmd, peelArgs_.buffer, VkDeviceSize(r) * sizeof(glm::uvec4));
        } else {
            PassPush push = setupPush;
            const std::uint64_t perGroup = std::uint64_t(kSetupMinGroups) * kGroupSize1D;
            push.batch = std::uint32_t(std::clamp<std::uint64_t>((range.count + perGroup - 1) / perGroup, 1, kSetupBatch));
            // Whole blocks of the setup pass's dispatch order (kSetupOrderBlocks).
            const std::uint64_t invocations = (std::uint64_t(range.count) + push.batch - 1) / push.batch;
            const std::uint64_t groups = (invocations + kGroupSize1D - 1) / kGroupSize1D;
            push.blockGroups = std::uint32_t((groups + kSetupOrderBlocks - 1) / kSetupOrderBlocks);
            run1D(cmd, *p.setup, push, std::uint64_t(push.blockGroups) * kSetupOrderBlocks * kGroupSize1D);
        }
        passBarrier(cmd);
        vk::timerMark(timer_, cmd, "setup");

        // The triangles setup left for clipping (usually none: an empty dispatch).
        PassPush push = indirectPush(batch.firstTriangle, bandFirst, bandRows);
        push.flags = flags | kArgsAfterSetup;
        recordArgs(cmd, push);
        push.flags = flags;
        vkCmdPushConstants(cmd, layout_.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, p.clip->pipeline);
        vkCmdDispatchIndirect(cmd, counters_.buffer, offsetof(Counters, clipArgs));
        passBarrier(cmd);
        vk::timerMark(timer_, cmd, "clip");
        recordArgs(cmd, push);
        vk::timerMark(timer_, cmd, "args");

        // The items of unclipped triangles, then those of clipped ones (raster.comp).
        // With binning, the items of tiles with several go through bins.comp
        // first, and the raster pass takes the others only.
        if (p.binTiles) recordBins(cmd, push, *p.binScatter, *p.binTiles);
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, p.raster->pipeline);
        vkCmdDispatchIndirect(cmd, counters_.buffer, offsetof(Counters, rasterArgs));
        passBarrier(cmd); // both update the visibility buffer
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, p.rasterClipped->pipeline);
        vkCmdDispatchIndirect(cmd, counters_.buffer, offsetof(Counters, clippedArgs));
        passBarrier(cmd);
        vk::timerMark(timer_, cmd, "raster");

        // Record the range's item count, then empty the list for the next range.
        computeBarrier(cmd, VK_ACCESS_SHADER_WRITE_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                       VK_ACCESS_TRANSFER_READ_BIT | VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT);
        VkBufferCopy copy = {offsetof(Counters, workCount), slot * sizeof(std::uint32_t), sizeof(std::uint32_t)};
        vkCmdCopyBuffer(cmd, counters_.buffer, rangeCounts_.buffer, 1, &copy);
        // The fill must follow the copy's read (same stage: an execution dependency).
        VkMemoryBarrier readDone = {VK_STRUCTURE_TYPE_MEMORY_BARRIER};
        vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 1, &readDone, 0,
                             nullptr, 0, nullptr);
        static_assert(offsetof(Counters, clipCount) == offsetof(Counters, workCount) + 8);
        static_assert(kMaxBinnedItems < 0x10000u, "bins_pass.h's scatter counts a tile's records in 16 bits");
        vkCmdFillBuffer(cmd, counters_.buffer, offsetof(Counters, workCount), 3 * sizeof(std::uint32_t), 0u);
        vkCmdFillBuffer(cmd, tileItems_.buffer, 0, VK_WHOLE_SIZE, 0u); // the counts are the range's
        computeBarrier(cmd, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
                       VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT);
    }

    // The timestamps a frame writes (timer.h), at most: the start, fast
    // Phong's pass, then per band clear, background, tiles and band copy,
    // vertex, planes and shade per batch, per range setup, clip, args, bins, binned
    // and raster (rasterizeRange, recordBins), and the transparent layers'
    // passes (recordTransparency). A short count loses the frame's last
    // passes, and with them its time (timerRead then gives none).
    std::uint32_t timerMarks(std::size_t bands, bool fastPhong, bool transparent) const {
        const std::size_t perRange = 6, ranges = ranges_.size(), batches = geometry_.batches.size();
        const std::size_t layers = transparent ? 1 + kMaxTransparentLayers * (1 + batches + perRange * ranges) : 0;
        return std::uint32_t(1 + (fastPhong ? 1 : 0) + bands * (4 + 3 * batches + perRange * ranges + layers));
    }

    // Binning of the range's unclipped items (bins.comp): the scan of the
    // tiles' counts, the records and the list of unbinned items, the raster
    // pass's dispatch over that list (args.comp), a workgroup per
    // kBinnedTilesPerGroup tiles with records (the binned raster pass
    // `tiles`). push: the indirect passes' (the args pass's); the raster
    // pass after this one gets it with the record capacity.
    void recordBins(VkCommandBuffer cmd, PassPush push, const vk::Program& scatter, const vk::Program& tiles) {
        push.first = std::uint32_t(recordCapacity_);
        vkCmdPushConstants(cmd, layout_.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
        // Each pass's writes are visible to the indirect reads after it: the
        // validation layer counts the scan's writes of the counters as every
        // bins.comp pass's (one shader module).
        auto barrier = [&] {
            computeBarrier(cmd, VK_ACCESS_SHADER_WRITE_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                           VK_ACCESS_INDIRECT_COMMAND_READ_BIT | VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT,
                           VK_PIPELINE_STAGE_DRAW_INDIRECT_BIT | VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT);
        };
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, binScan_.pipeline);
        vkCmdDispatch(cmd, 1, 1, 1);
        barrier();
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, scatter.pipeline);
        vkCmdDispatchIndirect(cmd, counters_.buffer, offsetof(Counters, rasterArgs));
        barrier();
        PassPush args = push;
        args.flags |= kArgsAfterBins;
        recordArgs(cmd, args);
        vkCmdPushConstants(cmd, layout_.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
        vk::timerMark(timer_, cmd, "bins");
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, tiles.pipeline);
        vkCmdDispatchIndirect(cmd, counters_.buffer, offsetof(Counters, binArgs));
        barrier();
        vk::timerMark(timer_, cmd, "binned");
    }

    // One band of the image (all of it unless it exceeds one storage buffer):
    // every pass over the band's rows, into the band's visibility and colour
    // buffers; with several bands, the colour is then copied into the image.
    // startTimer: band 0 begins the timer (false when a pass before it has).
    // pairs: the shade pass is passes.shadePairs (shadesPairs); spans: the
    // setup pass is passes.setupSpans (rowSpans); fused: the raster pass is
    // passes.rasterFused (fusesShading); fusedBins: the binned raster pass is
    // passes.binTilesFused (shadesBinnedTiles); planes: the planes pass runs
    // after each batch's vertex pass, the shade pass is passes.shadePlanes or shadePairsPlanes
    // (usesPlanes), and the fused raster pass reads them too.
    void record(VkCommandBuffer cmd, const ModelPasses& passes, std::uint32_t band, bool wireframe,
                bool startTimer, bool transparency, bool pairs, bool spans, bool fused, bool fusedBins, bool planes) {
        const std::uint32_t bandFirst = band * bandRows_, bandRows = std::min(bandRows_, height_ - bandFirst);
        if (band == 0 && startTimer) vk::timerBegin(timer_, cmd);
        if (band > 0) // the previous band's shade writes and copy are done with these buffers
            computeBarrier(cmd, VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_READ_BIT,
                           VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
                           VK_ACCESS_TRANSFER_WRITE_BIT | VK_ACCESS_SHADER_WRITE_BIT,
                           VK_PIPELINE_STAGE_TRANSFER_BIT | VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT);
        // Empty visibility is all ones: depth bits 0xffffffff exceed every depth in [0, 1).
        vkCmdFillBuffer(cmd, visibility_.buffer, 0, VK_WHOLE_SIZE, 0xffffffffu);
        vkCmdFillBuffer(cmd, counters_.buffer, 0, VK_WHOLE_SIZE, 0u);
        vkCmdFillBuffer(cmd, tileFlags_.buffer, 0, VK_WHOLE_SIZE, 0u);
        vkCmdFillBuffer(cmd, tileItems_.buffer, 0, VK_WHOLE_SIZE, 0u);
        if (transparency) vkCmdFillBuffer(cmd, peelState_.buffer, 0, VK_WHOLE_SIZE, 0u); // the ranges' lists, empty
        computeBarrier(cmd, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
                       VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT);
        vk::timerMark(timer_, cmd, "clear");
        if (shadeByTiles()) { // the shade pass writes covered pixels only
            fillBackground(cmd, bandRows);
            computeBarrier(cmd, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
                           VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT);
            vk::timerMark(timer_, cmd, "background");
        }

        auto bindBatch = [&](std::uint32_t b) {
            vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout_.layout, 0, 1, &layout_.sets[b], 0,
                                    nullptr);
        };

        std::size_t r = 0;
        for (std::uint32_t b = 0; b < geometry_.batches.size(); ++b) {
            const GpuBatch& batch = geometry_.batches[b];
            bindBatch(b);
            if (band == 0) { // each batch keeps its vertexOut for the later bands
                run1D(cmd, passes.vertex, {batch.vertexCount, 0, 0, batch.firstTriangle, 0, bandFirst, bandRows},
                      batch.vertexCount);
                passBarrier(cmd);
                vk::timerMark(timer_, cmd, "vertex");
                if (planes) { // the batch's planes, for the raster pass's fused tiles and the shade pass
                    run1D(cmd, passes.planes, {batch.triangleCount, 0, 0, batch.firstTriangle, 0, bandFirst, bandRows},
                          batch.triangleCount);
                    passBarrier(cmd);
                    vk::timerMark(timer_, cmd, "planes");
                }
            }

            const vk::Program* raster = binning() ? &rasterBinned_ : shadeByTiles() ? &rasterExclusive_ : &raster_;
            if (fused) raster = &passes.rasterFused[binning() ? 1 : 0][planes ? 1 : 0];
            const vk::Program* binTiles = nullptr;
            const vk::Program* binScatter = nullptr;
            const int skip = skipsBackRecords() ? 1 : 0;
            if (binning())
                binTiles = fusedBins ? &passes.binTilesFused[skip] : &binTiles_[texelLoads() ? 1 : 0][skip];
            if (binning()) binScatter = fusedBins ? &passes.binScatterFused[skip] : &binScatter_[skip];
            for (; r < ranges_.size() && ranges_[r].batch == b; ++r)
                rasterizeRange(cmd,
                               {binning() ? &passes.setupBinning : spans ? &passes.setupSpans : &passes.setup,
                                &passes.clip, raster,
                                shadeByTiles() ? &rasterExclusiveClipped_ : &rasterClipped_, false, binTiles,
                                binScatter},
                               r, band * ranges_.size() + r, 0, bandFirst, bandRows);
        }

        // The fast path shades the covered tiles only: the tiles the setup and
        // raster passes flagged go to a list (tiles.comp), the indirect
        // dispatches come from the args pass.
        const std::uint32_t maxGroupsX = ctx_.properties.limits.maxComputeWorkGroupCount[0];
        if (shadeByTiles()) {
            const std::uint32_t bandTiles = bandTileCount(bandRows);
            run1D(cmd, tiles_, {bandTiles, 0, 0, 0, 0, bandFirst, bandRows}, bandTiles);
            passBarrier(cmd);
            recordArgs(cmd, indirectPush(0, bandFirst, bandRows));
            passBarrier(cmd);
            vk::timerMark(timer_, cmd, "tiles");
        }

        // Shade once per batch: each dispatch takes the pixels its batch won.
        for (std::uint32_t b = 0; b < geometry_.batches.size(); ++b) {
            const GpuBatch& batch = geometry_.batches[b];
            bindBatch(b);
            // The fast path shades covered pixels only (the band is filled with the background).
            PassPush push = {batch.triangleCount, 0,        0, batch.firstTriangle,
                             b == 0 && !shadeByTiles() ? kShadeBackground : 0u, bandFirst, bandRows};
            if (shadeByTiles()) push.stride = maxGroupsX * kGroupSize1D; // the indirect dispatch's groups across
            vkCmdPushConstants(cmd, layout_.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
            const vk::Program& shade = planes ? (pairs ? passes.shadePairsPlanes : passes.shadePlanes)
                                       : pairs  ? passes.shadePairs[wireframe]
                                                : passes.shade[wireframe];
            vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, shade.pipeline);
            if (shadeByTiles()) {
                vkCmdDispatchIndirect(cmd, counters_.buffer, offsetof(Counters, shadeArgs));
            } else {
                vk::dispatch2D(cmd, shade, width_, bandRows);
            }
            // The pixels the covered-tile pass left for the homogeneous
            // interpolation, then their count emptied for the next batch.
            if (const vk::Program& homogeneous = passes.homogeneous[wireframe]; homogeneous.pipeline) {
                passBarrier(cmd);
                recordArgs(cmd, indirectPush(batch.firstTriangle, bandFirst, bandRows));
                vkCmdPushConstants(cmd, layout_.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
                vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, homogeneous.pipeline);
                vkCmdDispatchIndirect(cmd, counters_.buffer, offsetof(Counters, homogeneousArgs));
                computeBarrier(cmd, VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT,
                               VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                               VK_PIPELINE_STAGE_TRANSFER_BIT);
                vkCmdFillBuffer(cmd, counters_.buffer, offsetof(Counters, homogeneous), sizeof(glm::uvec4), 0u);
                computeBarrier(cmd, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
                               VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT,
                               VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT);
            }
            // Batches write different pixels of one buffer; the validation layer sees one buffer.
            if (b + 1 < geometry_.batches.size()) passBarrier(cmd);
            vk::timerMark(timer_, cmd, "shade");
        }
        if (transparency) recordTransparency(cmd, passes, wireframe, band, bandFirst, bandRows);
        if (bandCount() > 1) { // the band's rows into the image
            computeBarrier(cmd, VK_ACCESS_SHADER_WRITE_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                           VK_ACCESS_TRANSFER_READ_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT);
            const VkDeviceSize row = VkDeviceSize(width_) * sizeof(glm::vec4);
            VkBufferCopy copy = {0, bandFirst * row, bandRows * row};
            vkCmdCopyBuffer(cmd, color_.buffer, image_.buffer, 1, &copy);
            vk::timerMark(timer_, cmd, "band copy");
        }

        // Results are read by copies (staging) or by the host (mapped memory).
        computeBarrier(cmd, VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT,
                       VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
                       VK_ACCESS_TRANSFER_READ_BIT | VK_ACCESS_HOST_READ_BIT,
                       VK_PIPELINE_STAGE_TRANSFER_BIT | VK_PIPELINE_STAGE_HOST_BIT);
    }

    // The band's colour buffer, every pixel the background: its first row by
    // updates of at most 64 KiB (vkCmdUpdateBuffer's limit), the others copied
    // from it. Copies are memcpy on lavapipe, far cheaper than shader stores.
    void fillBackground(VkCommandBuffer cmd, std::uint32_t bandRows) {
        const VkDeviceSize row = VkDeviceSize(width_) * sizeof(glm::vec4);
        const std::size_t chunkPixels = 65536 / sizeof(glm::vec4);
        std::vector<glm::vec4> pixels(std::min<std::size_t>(width_, chunkPixels), backgroundColor_);
        for (std::size_t x = 0; x < width_; x += chunkPixels) {
            const std::size_t n = std::min<std::size_t>(chunkPixels, width_ - x);
            vkCmdUpdateBuffer(cmd, color_.buffer, x * sizeof(glm::vec4), n * sizeof(glm::vec4), pixels.data());
        }
        VkMemoryBarrier written = {VK_STRUCTURE_TYPE_MEMORY_BARRIER, nullptr, VK_ACCESS_TRANSFER_WRITE_BIT,
                                   VK_ACCESS_TRANSFER_READ_BIT};
        vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 1, &written, 0,
                             nullptr, 0, nullptr);
        std::vector<VkBufferCopy> copies(bandRows > 1 ? bandRows - 1 : 0);
        for (std::uint32_t y = 1; y < bandRows; ++y) copies[y - 1] = {0, y * row, row};
        if (!copies.empty()) vkCmdCopyBuffer(cmd, color_.buffer, color_.buffer, std::uint32_t(copies.size()), copies.data());
    }

    // Bands of the image: the per-pixel buffers are storage buffers, so an
    // image whose colour (16 bytes a pixel) exceeds one binding is rendered
    // in bands of rows that each fit (or of maxBandRows, for tests), and each
    // band's colour is copied into one image buffer.
    std::uint32_t bandCount() const { return bandRows_ ? (height_ + bandRows_ - 1) / bandRows_ : 1; }
    // 16x16 tiles of a band of `rows` rows (tileFlags: band-relative rows).
    std::uint32_t bandTileCount(std::uint32_t rows) const {
        return ((width_ + kTileSize - 1) / kTileSize) * ((rows + kTileSize - 1) / kTileSize);
    }

    void resizeFrame(int width, int height) {
        if (std::uint32_t(width) == width_ && std::uint32_t(height) == height_) return;
        const std::uint64_t row = std::uint64_t(width) * sizeof(glm::vec4);
        std::uint64_t rows = std::min<std::uint64_t>(maxStorageBufferBytes(ctx_) / row, std::uint64_t(height));
        if (split_.maxBandRows > 0) rows = std::min<std::uint64_t>(rows, split_.maxBandRows);
        if (rows == 0)
            throw InputError("image width " + std::to_string(width) + " needs " + std::to_string(row) +
                             " bytes of colour a row, beyond the device's limit of " +
                             std::to_string(maxStorageBufferBytes(ctx_)) +
                             " for one storage buffer (maxStorageBufferRange, maxMemoryAllocationSize)");
        const bool banded = rows < std::uint64_t(height);
        if (banded && ctx_.maxAllocationSize > 0 && row * height > ctx_.maxAllocationSize)
            throw InputError("image size " + std::to_string(width) + "x" + std::to_string(height) + " needs a " +
                             std::to_string(row * height / 1048576) + " MiB image, beyond the device's limit of " +
                             std::to_string(ctx_.maxAllocationSize / 1048576) +
                             " MiB for one allocation (maxMemoryAllocationSize)");
        vkDeviceWaitIdle(ctx_.device);
        vk::destroyBuffer(visibility_, ctx_);
        vk::destroyBuffer(color_, ctx_);
        vk::destroyBuffer(image_, ctx_);
        vk::destroyBuffer(tileFlags_, ctx_);
        vk::destroyBuffer(tileItems_, ctx_);
        vk::destroyBuffer(tileList_, ctx_);
        vk::destroyBuffer(homogeneousList_, ctx_);
        for (vk::Buffer* b : {&accum_, &layerKeys_, &prevKeys_}) vk::destroyBuffer(*b, ctx_); // made again when needed
        width_ = height_ = bandRows_ = 0; // until every buffer exists
        descriptorsDirty_ = true;
        const std::size_t pixels = std::size_t(width) * rows;
        vk::createBuffer(visibility_, ctx_, pixels * 8, kTexelReadUsage, vk::MemoryUse::Device);
        vk::createBuffer(color_, ctx_, pixels * 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::Device);
        vk::createBuffer(homogeneousList_, ctx_, pixels * 4, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::Device);
        if (banded) vk::createBuffer(image_, ctx_, row * height, 0, vk::MemoryUse::Device);
        const std::size_t tiles = std::size_t((width + kTileSize - 1) / kTileSize) * ((rows + kTileSize - 1) / kTileSize);
        vk::createBuffer(tileFlags_, ctx_, tiles * 4, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::Device);
        vk::createBuffer(tileList_, ctx_, tiles * 4, kTexelReadUsage, vk::MemoryUse::Device);
        // Image-aligned rows of tiles: a band that starts inside a tile reaches one row more.
        const std::size_t itemTiles = std::size_t((width + kTileSize - 1) / kTileSize) * ((rows + kTileSize - 1) / kTileSize + 1);
        // Four arrays (config.h): counts, and binning's first records, cursors and listed tiles.
        vk::createBuffer(tileItems_, ctx_, 4 * itemTiles * 4, kTexelReadUsage, vk::MemoryUse::Device);
        bandRows_ = std::uint32_t(rows);
        imageTiles_ = std::size_t((width + kTileSize - 1) / kTileSize) * ((height + kTileSize - 1) / kTileSize);
        width_ = width;
        height_ = height;
    }

    // The transparency buffers of the band (kept until the size changes).
    void ensureTransparency() {
        ensurePeelLists();
        if (accum_.buffer && layerKeys_.buffer && prevKeys_.buffer) return;
        const std::size_t pixels = std::size_t(width_) * bandRows_;
        descriptorsDirty_ = true;
        vk::createBuffer(accum_, ctx_, pixels * 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::Device);
        vk::createBuffer(layerKeys_, ctx_, pixels * 8, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::Device);
        vk::createBuffer(prevKeys_, ctx_, pixels * 8, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::Device);
    }

    // The transparent-triangle list (a place per triangle of the geometry),
    // the per-range counts and the per-range dispatches, for the current ranges.
    void ensurePeelLists() {
        auto ensure = [&](vk::Buffer& b, VkDeviceSize bytes, VkBufferUsageFlags usage) {
            if (b.buffer && b.size >= bytes) return;
            vkDeviceWaitIdle(ctx_.device);
            vk::destroyBuffer(b, ctx_);
            vk::createBuffer(b, ctx_, bytes, usage, vk::MemoryUse::Device);
            descriptorsDirty_ = true;
        };
        const VkDeviceSize ranges = std::max<std::size_t>(ranges_.size(), 1);
        ensure(transparentList_, 4 * VkDeviceSize(std::max<std::uint32_t>(geometry_.triangleCount, 1)),
               VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
        ensure(peelState_, 16 + 4 * ranges, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
        ensure(peelArgs_, 16 * ranges, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT);
    }

    // Depth peeling over the band, after the opaque shade (docs/scene-format.md,
    // "Transparency"): kMaxTransparentLayers times, the peel pass finds each
    // pixel's nearest transparent fragment in front of the opaque surface and
    // behind the last layer, and the layer pass composites it front to back
    // into the accumulation; then the accumulation goes over the colour.
    void recordTransparency(VkCommandBuffer cmd, const ModelPasses& passes, bool wireframe, std::uint32_t band,
                            std::uint32_t bandFirst, std::uint32_t bandRows) {
        const vk::Program& layer = passes.layer[wireframe];
        auto transferToShader = [&] {
            computeBarrier(cmd, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
                           VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT);
        };
        auto shaderToTransfer = [&] {
            computeBarrier(cmd, VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                           VK_ACCESS_TRANSFER_READ_BIT | VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT);
        };
        passBarrier(cmd);     // the opaque shade's colour, before the composite reads it
        shaderToTransfer();   // and every earlier pass's access before the fills
        vkCmdFillBuffer(cmd, accum_.buffer, 0, VK_WHOLE_SIZE, 0u); // C = 0, 1 - T = 0
        // No fragment yet. After each layer the key-move pass makes its keys
        // the previous layer's and empties them again, over the tiles the
        // layer covered (a pixel outside them has nothing behind the last layer).
        vkCmdFillBuffer(cmd, layerKeys_.buffer, 0, VK_WHOLE_SIZE, 0xffffffffu);
        for (std::uint32_t k = 0; k < kMaxTransparentLayers; ++k) {
            if (k > 0) shaderToTransfer();
            if (shadeByTiles()) { // the tiles this layer covers, listed afresh
                vkCmdFillBuffer(cmd, tileFlags_.buffer, 0, VK_WHOLE_SIZE, 0u);
                vkCmdFillBuffer(cmd, counters_.buffer, offsetof(Counters, tileCount), sizeof(std::uint32_t), 0u);
            }
            if (k == 0) vkCmdFillBuffer(cmd, peelState_.buffer, 0, sizeof(std::uint32_t), 1u); // peel the first layer
            transferToShader();
            // This layer's setup dispatches: the ranges' transparent triangles, or
            // none once the last layer found nothing; then `found` starts afresh.
            const std::uint32_t maxGroupsX = ctx_.properties.limits.maxComputeWorkGroupCount[0];
            PassPush argsPush = {std::uint32_t(ranges_.size()), 0, maxGroupsX * kGroupSize1D, 0, 0, bandFirst, bandRows};
            vkCmdPushConstants(cmd, layout_.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof argsPush, &argsPush);
            vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, peelArgsPass_.pipeline);
            vkCmdDispatch(cmd, std::uint32_t(ranges_.size()), 1, 1);
            computeBarrier(cmd, VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                           VK_ACCESS_INDIRECT_COMMAND_READ_BIT | VK_ACCESS_TRANSFER_WRITE_BIT,
                           VK_PIPELINE_STAGE_DRAW_INDIRECT_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT);
            vkCmdFillBuffer(cmd, peelState_.buffer, 0, sizeof(std::uint32_t), 0u);
            transferToShader();
            // The transparent triangles through setup, clip and raster in peel mode; their item
            // counts go to the layer's own slots of rangeCounts_.
            const RangePrograms peel = {&passes.peelSetup, &passes.peelClip, &rasterPeel_, &rasterPeelClipped_, true};
            const std::size_t slots = std::size_t(bandCount()) * ranges_.size();
            for (std::size_t r = 0; r < ranges_.size(); ++r) {
                if (r == 0 || ranges_[r].batch != ranges_[r - 1].batch)
                    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout_.layout, 0, 1,
                                            &layout_.sets[ranges_[r].batch], 0, nullptr);
                rasterizeRange(cmd, peel, r, (1 + k) * slots + band * ranges_.size() + r, k == 0 ? kFirstLayer : 0u,
                               bandFirst, bandRows);
            }
            if (shadeByTiles()) { // the covered tiles' list and the layer pass's indirect dispatch
                const std::uint32_t bandTiles = bandTileCount(bandRows);
                run1D(cmd, tiles_, {bandTiles, 0, 0, 0, 0, bandFirst, bandRows}, bandTiles);
                passBarrier(cmd);
                recordArgs(cmd, indirectPush(0, bandFirst, bandRows));
            }
            for (std::uint32_t b = 0; b < geometry_.batches.size(); ++b) {
                const GpuBatch& batch = geometry_.batches[b];
                vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout_.layout, 0, 1, &layout_.sets[b], 0,
                                        nullptr);
                PassPush push = {batch.triangleCount, 0, 0, batch.firstTriangle, 0, bandFirst, bandRows};
                if (shadeByTiles()) push.stride = maxGroupsX * kGroupSize1D; // the indirect dispatch's groups across
                vkCmdPushConstants(cmd, layout_.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
                vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layer.pipeline);
                if (shadeByTiles())
                    vkCmdDispatchIndirect(cmd, counters_.buffer, offsetof(Counters, shadeArgs));
                else
                    vk::dispatch2D(cmd, layer, width_, bandRows);
                passBarrier(cmd); // batches update the same accumulation
            }
            // prevKeys = layerKeys, layerKeys = none, over the same pixels.
            PassPush push = {0, 0, shadeByTiles() ? maxGroupsX * kGroupSize1D : 0u, 0, 0, bandFirst, bandRows};
            vkCmdPushConstants(cmd, layout_.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
            const vk::Program& move = shadeByTiles() ? moveKeysTiles_ : moveKeys_;
            vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, move.pipeline);
            if (shadeByTiles())
                vkCmdDispatchIndirect(cmd, counters_.buffer, offsetof(Counters, shadeArgs));
            else
                vk::dispatch2D(cmd, move, width_, bandRows);
            passBarrier(cmd);
            vk::timerMark(timer_, cmd, "layer");
        }
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, composite_.pipeline);
        PassPush push = {0, 0, 0, 0, 0, bandFirst, bandRows};
        vkCmdPushConstants(cmd, layout_.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
        vk::dispatch2D(cmd, composite_, width_, bandRows);
        vk::timerMark(timer_, cmd, "composite");
    }

    // The work list exists (also after a failed allocation) and holds at
    // least one triangle's items.
    void ensureWork() {
        if (work_.buffer && workCapacity_ >= std::min(imageTiles_, maxWorkCapacity())) return;
        // A first guess that fits typical frames: a few items per triangle
        // plus every tile of the image twice; grown on overflow.
        growWork(std::min(maxWorkCapacity(),
                          std::max<std::size_t>({65536, geometry_.triangleCount / 4 + 2 * imageTiles_, workCapacity_})));
    }

    // Every triangle's planes (usesPlanes), by global triangle index.
    std::size_t planesBytes() const {
        return std::max<std::size_t>(geometry_.triangleCount, 1) * kPlaneTexels * sizeof(glm::vec4);
    }

    void ensurePlanes() {
        if (planes_.size >= planesBytes()) return;
        vkDeviceWaitIdle(ctx_.device);
        vk::destroyBuffer(planes_, ctx_);
        descriptorsDirty_ = true;
        vk::createBuffer(planes_, ctx_, planesBytes(), kTexelReadUsage, vk::MemoryUse::Device);
    }

    // Binning's records (bins.comp), 64 bytes an item: as many as the work
    // list's items at most, grown to fit a frame's (refit), from a first
    // guess of every tile of the image twice.
    void ensureRecords() {
        if (binRecords_.buffer) return;
        growRecords(std::min(workCapacity_, std::max<std::size_t>(65536, 2 * imageTiles_)));
    }

    // The most records the list may hold: as many as the work list's items,
    // within one storage buffer's range (the raster pass finds the unbinned
    // items' list at the end of it), but never fewer than one triangle's
    // items can need (every tile of the image), like the work list.
    std::size_t maxRecordCapacity() const {
        return std::min<std::size_t>(
            workCapacity_, std::max<std::uint64_t>(maxStorageBufferBytes(ctx_) / kBinRecordBytes, imageTiles_));
    }

    void growRecords(std::size_t records) {
        vkDeviceWaitIdle(ctx_.device);
        vk::destroyBuffer(binRecords_, ctx_);
        recordCapacity_ = 0;
        descriptorsDirty_ = true;
        const std::size_t capacity = std::min(maxRecordCapacity(), records + records / 4);
        vk::createBuffer(binRecords_, ctx_, std::max<std::size_t>(capacity, 1) * kBinRecordBytes, kTexelReadUsage,
                         vk::MemoryUse::Device);
        recordCapacity_ = capacity;
    }

    void growWork(std::size_t items) {
        vkDeviceWaitIdle(ctx_.device);
        vk::destroyBuffer(work_, ctx_);
        workCapacity_ = 0;
        descriptorsDirty_ = true;
        std::size_t capacity = std::min(maxWorkCapacity(), items + items / 4);
        vk::createBuffer(work_, ctx_, capacity * 8, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::Device);
        workCapacity_ = capacity;
    }

    // Room for every triangle of the longest range (ranges only ever shrink).
    void ensureClipList() {
        std::size_t most = 1;
        for (const SetupRange& r : ranges_) most = std::max<std::size_t>(most, r.count);
        if (clipList_.size >= most * sizeof(std::uint32_t)) return;
        vkDeviceWaitIdle(ctx_.device);
        vk::destroyBuffer(clipList_, ctx_);
        descriptorsDirty_ = true;
        vk::createBuffer(clipList_, ctx_, most * sizeof(std::uint32_t), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                         vk::MemoryUse::Device);
    }

    // One item count per setup range and band, and again per transparent
    // layer (its peel pass), read back after the frame.
    void growRangeCounts() {
        const std::size_t bytes =
            std::max<std::size_t>((1 + kMaxTransparentLayers) * ranges_.size() * bandCount(), 1) * sizeof(std::uint32_t);
        if (rangeCounts_.size >= bytes) return;
        vkDeviceWaitIdle(ctx_.device);
        vk::destroyBuffer(rangeCounts_, ctx_);
        vk::createBuffer(rangeCounts_, ctx_, bytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::Readback);
    }

    void setLights(const FrameParams& f) {
        if (uploadLights(ctx_, pool_, lights_, f, lightBytes_)) descriptorsDirty_ = true;
        uniformLightBytes_ = frameLightCount(f) > 0 ? uploadUniformLights(ctx_, pool_, uniformLights_, f) : 0;
    }

    void writeDescriptors() {
        bool whole = true;
        for (std::uint32_t s = 0; s < geometry_.batches.size(); ++s) {
            const GpuBatch& batch = geometry_.batches[s];
            std::array<const vk::Buffer*, kBindingCount> b{};
            bindBatch(b, batch, frame_, geometry_.items, lights_);
            b[kBindingVisibility] = &visibility_;
            b[kBindingWork] = &work_;
            b[kBindingCounters] = &counters_;
            b[kBindingColor] = &color_;
            b[kBindingClipList] = &clipList_;
            b[kBindingUniformLights] = &uniformLights_;
            b[kBindingTileFlags] = &tileFlags_;
            b[kBindingTileItems] = &tileItems_;
            // Binning's records and the planes, or the batch's triangles in
            // their place until a frame needs them: a buffer of whole 16-byte
            // texels (the visibility buffer of an odd pixel count is not,
            // and a view short of its buffer turns the texel loads off).
            b[kBindingBinRecords] = binRecords_.buffer ? &binRecords_ : &batch.triangles;
            b[kBindingBinRecordsTexels] = binRecords_.buffer ? &binRecords_ : &batch.triangles;
            b[kBindingTileItemsTexels] = &tileItems_;
            b[kBindingPlanes] = planes_.buffer ? &planes_ : &batch.triangles;
            b[kBindingPlanesTexels] = planes_.buffer ? &planes_ : &batch.triangles;
            b[kBindingTileList] = &tileList_;
            b[kBindingHomogeneous] = &homogeneousList_;
            b[kBindingFastPhong] = &fastPhong_.buffer;
            // Transparency's buffers, or the visibility buffer in their place until a frame needs them.
            b[kBindingAccum] = accum_.buffer ? &accum_ : &visibility_;
            b[kBindingLayerKeys] = layerKeys_.buffer ? &layerKeys_ : &visibility_;
            b[kBindingPrevKeys] = prevKeys_.buffer ? &prevKeys_ : &visibility_;
            b[kBindingTransparentList] = transparentList_.buffer ? &transparentList_ : &visibility_;
            b[kBindingPeel] = peelState_.buffer ? &peelState_ : &visibility_;
            b[kBindingPeelArgs] = peelArgs_.buffer ? &peelArgs_ : &visibility_;
            b[kBindingVisibilityTexels] = &visibility_;
            b[kBindingTrianglesTexels] = &batch.triangles;
            b[kBindingItemsTexels] = &geometry_.items;
            b[kBindingVertexOutTexels] = &batch.vertexOut;
            b[kBindingNormalsTexels] = &batch.normals;
            b[kBindingPositionsTexels] = &batch.positions;
            b[kBindingFaceColorTexels] = &batch.faceColor;
            b[kBindingTileListTexels] = &tileList_;
            b[kBindingCountersTexels] = &counters_;
            b[kBindingLightsTexels] = &lights_;
            if (!vk::writeDescriptors(ctx_, layout_, s, b)) whole = false;
        }
        texelViewsWhole_ = whole;
        descriptorsDirty_ = false;
    }

    void destroy() {
        if (ctx_.device) vkDeviceWaitIdle(ctx_.device);
        for (vk::Buffer* b : {&frame_, &counters_, &rangeCounts_, &lights_, &uniformLights_, &visibility_, &work_,
                              &color_, &clipList_, &image_, &tileFlags_, &tileItems_, &binRecords_, &tileList_,
                              &homogeneousList_, &planes_, &accum_,
                              &layerKeys_, &prevKeys_,
                              &transparentList_, &peelState_, &peelArgs_})
            vk::destroyBuffer(*b, ctx_);
        destroyGeometry(geometry_, ctx_);
        vk::destroyTimer(timer_, ctx_);
        for (auto& [key, m] : passes_)
            for (vk::Program* p :
                 {&m.vertex, &m.setup, &m.setupSpans, &m.setupBinning, &m.clip, &m.shade[0], &m.shade[1], &m.shadePairs[0],
                  &m.shadePairs[1], &m.layer[0], &m.layer[1], &m.homogeneous[0], &m.homogeneous[1],
                  &m.peelSetup, &m.peelClip, &m.rasterFused[0][0], &m.rasterFused[0][1], &m.rasterFused[1][0], &m.rasterFused[1][1],
                  &m.binTilesFused[0], &m.binTilesFused[1], &m.binScatterFused[0], &m.binScatterFused[1],
                  &m.planes,
                  &m.shadePlanes, &m.shadePairsPlanes})
                vk::destroyProgram(*p, ctx_);
        passes_.clear();
        for (vk::Program* p :
             {&args_, &raster_, &rasterClipped_, &rasterExclusive_, &rasterExclusiveClipped_, &rasterPeel_, &rasterPeelClipped_, &tiles_, &composite_,
              &peelArgsPass_, &moveKeys_, &moveKeysTiles_, &rasterBinned_, &binScan_,
              &binScatter_[0], &binScatter_[1], &binTiles_[0][0], &binTiles_[0][1], &binTiles_[1][0],
              &binTiles_[1][1]})
            vk::destroyProgram(*p, ctx_);
        destroyFastPhong(fastPhong_, ctx_);
        vk::destroyPipelineLayout(layout_, ctx_);
        if (pool_) vkDestroyCommandPool(ctx_.device, pool_, nullptr);
        pool_ = VK_NULL_HANDLE;
    }

    vk::Context& ctx_;
    SplitOptions split_;
    VkCommandPool pool_ = VK_NULL_HANDLE;
    vk::PipelineLayout layout_;
    glm::vec4 backgroundColor_{0.0f}; // this frame's
    vk::Program args_, raster_, rasterClipped_, rasterExclusive_, rasterExclusiveClipped_, rasterPeel_, rasterPeelClipped_, tiles_, composite_,
        peelArgsPass_, moveKeys_, moveKeysTiles_;
    vk::Program rasterBinned_; // rasterExclusive_ over the items binning left (bins.comp's list)
    // bins.comp; binTiles_[1] reads through texel views; binScatter_[1] and binTiles_[.][1] skip back
    // records (skipsBackRecords)
    vk::Program binScan_, binScatter_[2], binTiles_[2][2];
    FastPhongPass fastPhong_;
    // By transparency, frame model, lighting features, light count, texel loads, interpolation mode,
    // positional lights and flat's facets per pixel (passesFor).
    std::map<std::array<std::uint32_t, 8>, ModelPasses> passes_;
    vk::Timer timer_;
    GpuGeometry geometry_;
    std::vector<SetupRange> ranges_; // in batch order
    vk::Buffer frame_, counters_, rangeCounts_, lights_, visibility_, work_, color_;
    vk::Buffer clipList_;      // uint per triangle of the longest setup range
    vk::Buffer image_;         // the whole image's colour when it is rendered in bands (bandCount() > 1)
    vk::Buffer tileFlags_, tileList_; // uint per 16x16 tile of a band: covered, and the covered tiles' list
    vk::Buffer tileItems_;            // 4 uint per image-aligned tile reaching into a band: its work items, bins
    vk::Buffer binRecords_;           // bins.comp's records, recordCapacity_ of them
    vk::Buffer accum_, layerKeys_, prevKeys_; // transparency, per pixel of a band (once a frame has it)
    // Transparency's lists (bindings.h): per triangle, per setup range (+ a found flag), per range's dispatch.
    vk::Buffer transparentList_, peelState_, peelArgs_;
    vk::Buffer homogeneousList_; // uint per pixel of a band (kBindingHomogeneous)
    vk::Buffer planes_;          // kPlaneTexels vec4s per triangle (usesPlanes)
    vk::Buffer uniformLights_; // lights.h's uniform array: read by passes specialized to the light count
    std::uint32_t width_ = 0, height_ = 0;
    std::uint32_t bandRows_ = 0; // rows of a band (the last may have fewer)
    std::size_t imageTiles_ = 0;
    std::size_t workCapacity_ = 0;
    std::size_t recordCapacity_ = 0;
    std::size_t lightBytes_ = 0, uniformLightBytes_ = 0;
    bool descriptorsDirty_ = true;
    bool texelViewsWhole_ = false; // every texel view covers its whole buffer (writeDescriptors)
};

} // namespace

std::unique_ptr<BackendImpl> createComputeBackend(vk::Context& ctx, const SplitOptions& split) {
    return std::make_unique<ComputeBackend>(ctx, split);
}

} // namespace vkshade

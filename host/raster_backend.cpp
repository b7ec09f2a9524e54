// The raster backend: Vulkan's own graphics pipeline on the same device, the
// oracle and baseline for the compute pipeline, written as a graphics
// programmer would for it. One draw per run of a draw item's triangles, in
// triangle order: indexed, from vertex buffers (positions, normals), with the
// item's material in push constants and a pipeline specialized for its
// shading model and interpolation (draw.h), the lights through a texel view
// of their storage buffer (lights.h says why). Flat items are drawn from a
// non-indexed stream that a compute pre-pass (facets.comp) writes with the
// facet colour at every corner. The target is an offscreen
// R32G32B32A32_SFLOAT colour and D32_SFLOAT depth attachment; the colour
// image is copied to a buffer and read back.
#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <unordered_map>

#include "backend.h"
#include "check.h"
#include "program.h"
#include "timer.h"

#include "draw.frag.h"
#include "draw.vert.h"
#include "facets.comp.h"
#include "peel.frag.h"
#include "pull.vert.h"
#include "composite.comp.h"

namespace vkshade {
namespace {

using namespace gpu;

constexpr VkFormat kColorFormat = VK_FORMAT_R32G32B32A32_SFLOAT;
constexpr VkFormat kDepthFormat = VK_FORMAT_D32_SFLOAT;

// The bindings of config.h up to the lights' texel view, the only view the
// draws read (lights.h). The compute pipeline's bindings here are unused
// (pointed at the triangles); kBindingFaceColor holds the batch's flat stream
// once a frame needs it (the triangles until then).
constexpr std::uint32_t kRasterBindings = kBindingLightsTexels + 1;
constexpr std::array<vk::BindingType, kRasterBindings> kBindingTypes = [] {
    std::array<vk::BindingType, kRasterBindings> t{};
    t[kBindingFrame].type = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
    t[kBindingUniformLights].type = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
    t[kBindingLightsTexels] = {VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, VK_FORMAT_R32G32B32A32_UINT};
    return t;
}();
constexpr std::uint32_t kPushBytes = std::max<std::uint32_t>(sizeof(PassPush), sizeof(DrawPushGpu));
constexpr VkShaderStageFlags kStages =
    VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT | VK_SHADER_STAGE_COMPUTE_BIT;

// Bytes per pixel: colour attachment (16), depth attachment (4), readback buffer (16).
constexpr std::size_t kBytesPerPixel = 16 + 4 + 16;
// And with transparency: the accumulation image and its copy (16 each), two layers of keys (8 each).
constexpr std::size_t kTransparencyBytesPerPixel = 16 + 16 + 8 + 8;

// gl_VertexIndex is a signed 32-bit int: at most this many triangles per draw
// (a cap on the batch size).
constexpr std::uint64_t kMaxDrawTriangles = std::uint64_t(std::numeric_limits<std::int32_t>::max()) / 3;

// An image, its memory and its view; owned, destroyed by destroyAttachment.
struct Attachment {
    VkImage image = VK_NULL_HANDLE;
    VkDeviceMemory memory = VK_NULL_HANDLE;
    VkImageView view = VK_NULL_HANDLE;
    VkDeviceSize bytes = 0;
};

void destroyAttachment(Attachment& a, const vk::Context& ctx) {
    if (a.view) vkDestroyImageView(ctx.device, a.view, nullptr);
    if (a.image) vkDestroyImage(ctx.device, a.image, nullptr);
    if (a.memory) vkFreeMemory(ctx.device, a.memory, nullptr);
    a = {};
}

// A 2D single-sample optimal-tiling image in device-local memory with a view of it.
void createAttachment(Attachment& a, const vk::Context& ctx, VkFormat format, VkImageUsageFlags usage,
                      VkImageAspectFlags aspect, std::uint32_t width, std::uint32_t height) {
    VkImageCreateInfo info = {VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
    info.imageType = VK_IMAGE_TYPE_2D;
    info.format = format;
    info.extent = {width, height, 1};
    info.mipLevels = 1;
    info.arrayLayers = 1;
    info.samples = VK_SAMPLE_COUNT_1_BIT;
    info.tiling = VK_IMAGE_TILING_OPTIMAL;
    info.usage = usage;
    info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
    info.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    VK_CHECK(vkCreateImage(ctx.device, &info, nullptr, &a.image));
    try {
        VkMemoryRequirements req;
        vkGetImageMemoryRequirements(ctx.device, a.image, &req);
        VkMemoryAllocateInfo alloc = {VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
        alloc.allocationSize = req.size;
        alloc.memoryTypeIndex =
            vk::findMemoryType(ctx, req.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
        VK_CHECK(vk::injectedFault(ctx, vk::FaultPlan::Kind::Allocate));
        VK_CHECK(vkAllocateMemory(ctx.device, &alloc, nullptr, &a.memory));
        VK_CHECK(vkBindImageMemory(ctx.device, a.image, a.memory, 0));
        a.bytes = req.size;

        VkImageViewCreateInfo viewInfo = {VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
        viewInfo.image = a.image;
        viewInfo.viewType = VK_IMAGE_VIEW_TYPE_2D;
        viewInfo.format = format;
        viewInfo.subresourceRange = {aspect, 0, 1, 0, 1};
        VK_CHECK(vkCreateImageView(ctx.device, &viewInfo, nullptr, &a.view));
    } catch (...) {
        destroyAttachment(a, ctx);
        throw;
    }
}

void requireFormat(const vk::Context& ctx, VkFormat format, VkFormatFeatureFlags features, const char* what) {
    VkFormatProperties props;
    vkGetPhysicalDeviceFormatProperties(ctx.physicalDevice, format, &props);
    if ((props.optimalTilingFeatures & features) != features)
        throw std::runtime_error(std::string("the raster backend needs ") + what + " on the Vulkan device '" +
                                 ctx.properties.deviceName + "'");
}

// One single-sample attachment without stencil.
VkAttachmentDescription attachment(VkFormat format, VkAttachmentLoadOp load, VkAttachmentStoreOp store,
                                   VkImageLayout initial, VkImageLayout final) {
    VkAttachmentDescription a = {};
    a.format = format;
    a.samples = VK_SAMPLE_COUNT_1_BIT;
    a.loadOp = load;
    a.storeOp = store;
    a.stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
    a.stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
    a.initialLayout = initial;
    a.finalLayout = final;
    return a;
}

// A render pass of one subpass: attachment 0 the colour, 1 the depth, with
// the external dependencies before (deps[0]) and after (deps[1]) it.
VkRenderPass createRenderPass(const vk::Context& ctx, const VkAttachmentDescription (&attachments)[2],
                              const VkSubpassDependency (&deps)[2]) {
    VkAttachmentReference colorRef = {0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
    VkAttachmentReference depthRef = {1, VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL};
    VkSubpassDescription subpass = {};
    subpass.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
    subpass.colorAttachmentCount = 1;
    subpass.pColorAttachments = &colorRef;
    subpass.pDepthStencilAttachment = &depthRef;
    VkRenderPassCreateInfo info = {VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
    info.attachmentCount = 2;
    info.pAttachments = attachments;
    info.subpassCount = 1;
    info.pSubpasses = &subpass;
    info.dependencyCount = 2;
    info.pDependencies = deps;
    VkRenderPass pass;
    VK_CHECK(vkCreateRenderPass(ctx.device, &info, nullptr, &pass));
    return pass;
}

// Colour (cleared to the background, then copied out) and depth (cleared to
// 1, stored only for transparency's layers: keepDepth). The external
// dependencies order the clears after the previous frame's attachment writes
// and copy, and the copy after this frame's writes; the colour image ends in
// TRANSFER_SRC_OPTIMAL for the copy.
VkRenderPass createOpaqueRenderPass(const vk::Context& ctx, bool keepDepth) {
    const VkAttachmentDescription attachments[2] = {
        attachment(kColorFormat, VK_ATTACHMENT_LOAD_OP_CLEAR, VK_ATTACHMENT_STORE_OP_STORE, VK_IMAGE_LAYOUT_UNDEFINED,
                   VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL),
        attachment(kDepthFormat, VK_ATTACHMENT_LOAD_OP_CLEAR,
                   keepDepth ? VK_ATTACHMENT_STORE_OP_STORE : VK_ATTACHMENT_STORE_OP_DONT_CARE,
                   VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL)};
    const VkPipelineStageFlags attachmentStages = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT |
                                                  VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT |
                                                  VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT;
    VkSubpassDependency deps[2] = {};
    deps[0].srcSubpass = VK_SUBPASS_EXTERNAL;
    deps[0].dstSubpass = 0;
    deps[0].srcStageMask = attachmentStages | VK_PIPELINE_STAGE_TRANSFER_BIT;
    deps[0].srcAccessMask =
        VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
    deps[0].dstStageMask = attachmentStages;
    deps[0].dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT |
                            VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_READ_BIT |
                            VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
    deps[1].srcSubpass = 0;
    deps[1].dstSubpass = VK_SUBPASS_EXTERNAL;
    deps[1].srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    deps[1].srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
    deps[1].dstStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT;
    deps[1].dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
    return createRenderPass(ctx, attachments, deps);
}

// The render pass of transparency's peel and layer draws: the accumulation
// (cleared to 0 by the first layer's peel draw: clearAccum; kept after) and
// the opaque pass's depth, loaded and kept. The external dependencies are
// broad: every pass before may have written the attachments or the key
// buffers (fragment atomics, fills, copies).
VkRenderPass createPeelRenderPass(const vk::Context& ctx, bool clearAccum) {
    const VkAttachmentDescription attachments[2] = {
        attachment(kColorFormat, clearAccum ? VK_ATTACHMENT_LOAD_OP_CLEAR : VK_ATTACHMENT_LOAD_OP_LOAD,
                   VK_ATTACHMENT_STORE_OP_STORE,
                   clearAccum ? VK_IMAGE_LAYOUT_UNDEFINED : VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                   VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL),
        attachment(kDepthFormat, VK_ATTACHMENT_LOAD_OP_LOAD, VK_ATTACHMENT_STORE_OP_STORE,
                   VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL)};
    const VkPipelineStageFlags stages = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT |
                                        VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT |
                                        VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT;
    const VkAccessFlags access = VK_ACCESS_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT |
                                 VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_READ_BIT |
                                 VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT | VK_ACCESS_SHADER_READ_BIT |
                                 VK_ACCESS_SHADER_WRITE_BIT;
    VkSubpassDependency deps[2] = {};
    deps[0].srcSubpass = VK_SUBPASS_EXTERNAL;
    deps[0].dstSubpass = 0;
    deps[0].srcStageMask = stages | VK_PIPELINE_STAGE_TRANSFER_BIT;
    deps[0].srcAccessMask = access | VK_ACCESS_TRANSFER_WRITE_BIT;
    deps[0].dstStageMask = stages;
    deps[0].dstAccessMask = access;
    deps[1].srcSubpass = 0;
    deps[1].dstSubpass = VK_SUBPASS_EXTERNAL;
    deps[1].srcStageMask = stages;
    deps[1].srcAccessMask = access;
    deps[1].dstStageMask = stages | VK_PIPELINE_STAGE_TRANSFER_BIT;
    deps[1].dstAccessMask = access | VK_ACCESS_TRANSFER_READ_BIT | VK_ACCESS_TRANSFER_WRITE_BIT;
    return createRenderPass(ctx, attachments, deps);
}

// What a draw pipeline is specialized for (draw.h's constants 0, 1, 4, 5, 6
// and 7, lights.h's 10 and 13; lights.h's 11 is always on) and its cull mode.
struct DrawKey {
    std::uint32_t model = kShadingConstant;
    std::uint32_t interpolation = kInterpolationScreen;
    VkBool32 storageLights = VK_FALSE;
    std::uint32_t lighting = kLightingAll; // kLighting* features
    VkBool32 wireframe = VK_FALSE;
    std::uint32_t layerPass = 0; // draw.h's kOpaqueDraw, kPeelDraw, kLayerDraw
    Cull cull = Cull::None;
    std::uint32_t lightCount = 0; // lights.h's kLightCount: 0, or 1 to kMaxUnrolledLights
    std::uint32_t positional = 0xffffffffu; // lights.h's kPositionalLights (positionalLights)
    std::size_t index() const {
        std::size_t i = std::size_t(model);
        i = i * 2 + interpolation;
        i = i * 2 + storageLights;
        i = i * 8 + lighting;
        i = i * 2 + wireframe;
        i = i * 3 + layerPass;
        i = i * 2 + (cull == Cull::Back);
        i = i * (kMaxUnrolledLights + 1) + lightCount;
        // A mask of the unrolled lights, or every bit (kMaxUnrolledLights bits, then one more value).
        return i * ((1u << kMaxUnrolledLights) + 1) +
               (positional == 0xffffffffu ? (1u << kMaxUnrolledLights) : positional);
    }
};
constexpr std::uint32_t kOpaqueDraw = 0, kPeelDraw = 1, kLayerDraw = 2;

// draw.h's kPulled: the draw is not indexed and pull.vert fetches its corners.
bool pulledDraw(const DrawKey& key) {
    return (key.model == kShadingTriangles || key.model == kShadingPhongFast || key.wireframe ||
            key.layerPass != kOpaqueDraw) &&
           key.model != kShadingFlat;
}

// The draw pipeline of one key: vertex inputs as draw.h describes (flat: one
// stream of 32-byte corners; pulled draws none; otherwise positions at binding 0 and normals at
// binding 1, 16 bytes a vertex, xyz read), triangle lists, depth clamp off,
// the key's cull mode with counter-clockwise front faces (the projection
// flips y, so a facet the viewer sees counter-clockwise has positive Vulkan
// area), one sample, depth test LESS with writes (equal depth keeps the first
// triangle; depth 1 fails against the clear value 1), no blending. Peel and
// layer draws test against the opaque depth without writing it; peel draws
// write no colour, layer draws blend front to back (C += (1 - a) src, a +=
// (1 - a) src.a). Viewport and scissor are dynamic, so one pipeline serves every image size.
VkPipeline createDrawPipeline(const vk::Context& ctx, VkPipelineLayout layout, VkRenderPass pass,
                              VkShaderModule vert, VkShaderModule frag, const DrawKey& key) {
    // Constant 11: the lights through their texel view, not the uniform
    // array (lights.h's texelLightAt: no re-specialization at every bind on
    // lavapipe). The view covers at least the 65536 texels Vulkan guarantees,
    // more than the kMaxUniformLights lights that are ever read through it.
    const std::uint32_t constants[9] = {key.model,     key.interpolation, key.storageLights, key.lighting,
                                        key.wireframe, key.layerPass,     key.lightCount,    VK_TRUE,
                                        key.positional};
    const VkSpecializationMapEntry entries[9] = {{0, 0, 4},   {1, 4, 4},   {4, 8, 4},   {5, 12, 4}, {6, 16, 4},
                                                 {7, 20, 4}, {10, 24, 4}, {11, 28, 4}, {13, 32, 4}};
    VkSpecializationInfo spec = {9, entries, sizeof constants, constants};
    VkPipelineShaderStageCreateInfo stages[2] = {};
    stages[0] = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
    stages[0].stage = VK_SHADER_STAGE_VERTEX_BIT;
    stages[0].module = vert;
    stages[0].pName = "main";
    stages[0].pSpecializationInfo = &spec;
    stages[1] = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
    stages[1].stage = VK_SHADER_STAGE_FRAGMENT_BIT;
    stages[1].module = frag;
    stages[1].pName = "main";
    stages[1].pSpecializationInfo = &spec;

    VkVertexInputBindingDescription bindings[2] = {{0, 16, VK_VERTEX_INPUT_RATE_VERTEX},
                                                   {1, 16, VK_VERTEX_INPUT_RATE_VERTEX}};
    VkVertexInputAttributeDescription attributes[2] = {{0, 0, VK_FORMAT_R32G32B32_SFLOAT, 0},
                                                       {1, 1, VK_FORMAT_R32G32B32_SFLOAT, 0}};
    std::uint32_t bindingCount = 2, attributeCount = 2;
    if (pulledDraw(key)) {
        bindingCount = attributeCount = 0;
    } else if (key.model == kShadingFlat) { // one stream: position, then colour
        bindings[0].stride = kRasterFlatBytes / 3;
        attributes[1] = {1, 0, VK_FORMAT_R32G32B32_SFLOAT, 16};
        bindingCount = 1;
    } else if (key.model == kShadingConstant) { // location 1 is unused: fed from the positions
        attributes[1].binding = 0;
        bindingCount = 1;
    }
    VkPipelineVertexInputStateCreateInfo vertexInput = {
        VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
    vertexInput.vertexBindingDescriptionCount = bindingCount;
    vertexInput.pVertexBindingDescriptions = bindings;
    vertexInput.vertexAttributeDescriptionCount = attributeCount;
    vertexInput.pVertexAttributeDescriptions = attributes;
    VkPipelineInputAssemblyStateCreateInfo assembly = {
        VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
    assembly.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
    VkPipelineViewportStateCreateInfo viewport = {VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
    viewport.viewportCount = 1;
    viewport.scissorCount = 1;

    VkPipelineRasterizationStateCreateInfo raster = {
        VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
    raster.depthClampEnable = VK_FALSE;
    raster.rasterizerDiscardEnable = VK_FALSE;
    raster.polygonMode = VK_POLYGON_MODE_FILL;
    raster.cullMode = key.cull == Cull::Back ? VK_CULL_MODE_BACK_BIT : VK_CULL_MODE_NONE;
    raster.frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
    raster.depthBiasEnable = VK_FALSE;
    raster.lineWidth = 1.0f;

    VkPipelineMultisampleStateCreateInfo multisample = {
        VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
    multisample.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;

    VkPipelineDepthStencilStateCreateInfo depth = {
        VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
    depth.depthTestEnable = VK_TRUE;
    depth.depthWriteEnable = key.layerPass == kOpaqueDraw ? VK_TRUE : VK_FALSE;
    depth.depthCompareOp = VK_COMPARE_OP_LESS;

    VkPipelineColorBlendAttachmentState blendAttachment = {};
    blendAttachment.blendEnable = VK_FALSE;
    blendAttachment.colorWriteMask = VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT |
                                     VK_COLOR_COMPONENT_B_BIT | VK_COLOR_COMPONENT_A_BIT;
    if (key.layerPass == kPeelDraw) blendAttachment.colorWriteMask = 0;
    if (key.layerPass == kLayerDraw) {
        blendAttachment.blendEnable = VK_TRUE;
        blendAttachment.srcColorBlendFactor = blendAttachment.srcAlphaBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_DST_ALPHA;
        blendAttachment.dstColorBlendFactor = blendAttachment.dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
        blendAttachment.colorBlendOp = blendAttachment.alphaBlendOp = VK_BLEND_OP_ADD;
    }
    VkPipelineColorBlendStateCreateInfo blend = {VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
    blend.attachmentCount = 1;
    blend.pAttachments = &blendAttachment;

    VkDynamicState dynamicStates[] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
    VkPipelineDynamicStateCreateInfo dynamic = {VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
    dynamic.dynamicStateCount = 2;
    dynamic.pDynamicStates = dynamicStates;

    VkGraphicsPipelineCreateInfo info = {VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
    info.stageCount = 2;
    info.pStages = stages;
    info.pVertexInputState = &vertexInput;
    info.pInputAssemblyState = &assembly;
    info.pViewportState = &viewport;
    info.pRasterizationState = &raster;
    info.pMultisampleState = &multisample;
    info.pDepthStencilState = &depth;
    info.pColorBlendState = &blend;
    info.pDynamicState = &dynamic;
    info.layout = layout;
    info.renderPass = pass;
    info.subpass = 0;
    VkPipeline pipeline;
    VK_CHECK(vkCreateGraphicsPipelines(ctx.device, VK_NULL_HANDLE, 1, &info, nullptr, &pipeline));
    return pipeline;
}

void memoryBarrier(VkCommandBuffer cmd, VkPipelineStageFlags srcStage, VkAccessFlags srcAccess,
                   VkPipelineStageFlags dstStage, VkAccessFlags dstAccess) {
    VkMemoryBarrier b = {VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    b.srcAccessMask = srcAccess;
    b.dstAccessMask = dstAccess;
    vkCmdPipelineBarrier(cmd, srcStage, dstStage, 0, 1, &b, 0, nullptr, 0, nullptr);
}

class RasterBackend final : public BackendImpl {
  public:
    RasterBackend(vk::Context& ctx, const SplitOptions& split) : ctx_(ctx), split_(split) {
        std::uint32_t familyCount = 0;
        vkGetPhysicalDeviceQueueFamilyProperties(ctx.physicalDevice, &familyCount, nullptr);
        std::vector<VkQueueFamilyProperties> families(familyCount);
        vkGetPhysicalDeviceQueueFamilyProperties(ctx.physicalDevice, &familyCount, families.data());
        if (ctx.queueFamily >= familyCount || !(families[ctx.queueFamily].queueFlags & VK_QUEUE_GRAPHICS_BIT))
            throw std::runtime_error(
                std::string("the raster backend needs a graphics queue, and the Vulkan device '") +
                ctx.properties.deviceName + "' has none");
        requireFormat(ctx, kColorFormat,
                      VK_FORMAT_FEATURE_COLOR_ATTACHMENT_BIT | VK_FORMAT_FEATURE_TRANSFER_SRC_BIT,
                      "R32G32B32A32_SFLOAT colour attachments");
        requireFormat(ctx, kDepthFormat, VK_FORMAT_FEATURE_DEPTH_STENCIL_ATTACHMENT_BIT,
                      "D32_SFLOAT depth attachments");

        try {
            VkCommandPoolCreateInfo poolInfo = {VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
            poolInfo.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
            poolInfo.queueFamilyIndex = ctx.queueFamily;
            VK_CHECK(vkCreateCommandPool(ctx.device, &poolInfo, nullptr, &pool_));
            vk::createPipelineLayout(layout_, ctx, kBindingTypes, kStages, kPushBytes);
            // Constants 2-5 of bindings.h: every model, clipping (unused), the
            // lights from the storage buffer, every lighting feature (one
            // evaluation a triangle).
            const std::uint32_t facetSpec[] = {kFrameModelAny, 1, 1, kLightingAll};
            vk::createComputeProgram(facets_, ctx, layout_, kSpv_facets_comp, kGroupSize1D, 1, facetSpec);
            createFastPhong(fastPhong_, ctx, layout_);
            vert_ = vk::createShaderModule(ctx, kSpv_draw_vert);
            pull_ = vk::createShaderModule(ctx, kSpv_pull_vert);
            frag_ = vk::createShaderModule(ctx, kSpv_draw_frag);
            renderPass_ = createOpaqueRenderPass(ctx, false);
            renderPassKeep_ = createOpaqueRenderPass(ctx, true);
            peelFirst_ = createPeelRenderPass(ctx, true);
            peelPass_ = createPeelRenderPass(ctx, false);
            peelFrag_ = vk::createShaderModule(ctx, kSpv_peel_frag);
            // The composite of transparency's layers over the opaque colour.
            vk::createComputeProgram(composite_, ctx, layout_, kSpv_composite_comp, kGroupSize2D, kGroupSize2D);
            vk::createTimer(timer_, ctx, 8);
            vk::createBuffer(frame_, ctx, sizeof(FrameGpu), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                             vk::MemoryUse::Device);
        } catch (...) {
            destroy();
            throw;
        }
    }

    ~RasterBackend() override { destroy(); }

    void upload(const Geometry& geometry) override {
        vkDeviceWaitIdle(ctx_.device);
        destroyFlatStreams();
        std::uint64_t cap = split_.maxBatchTriangles > 0 ? std::min<std::uint64_t>(split_.maxBatchTriangles, kMaxDrawTriangles)
                                                         : kMaxDrawTriangles;
        uploadGeometry(geometry_, ctx_, pool_, geometry, GeometryUse::Raster, cap);
        sizeFastPhong(fastPhong_, ctx_, geometry_.triangleCount);
        flat_.resize(geometry_.batches.size());
        vk::allocateSets(layout_, ctx_, std::uint32_t(geometry_.batches.size()));
        descriptorsDirty_ = true;
    }

    void timePasses(bool on) override { timer_.passes = on; }

    const vk::Buffer& renderToDevice(const FrameParams& f, FrameStats& stats) override {
        const bool transparent = hasTransparency(f);
        if (transparent && !ctx_.fragmentStores)
            throw RenderError(std::string("transparency in the raster backend needs the Vulkan feature "
                                          "fragmentStoresAndAtomics, which the device '") +
                              ctx_.properties.deviceName + "' lacks");
        checkImageSize(ctx_, f.width, f.height, kBytesPerPixel + (transparent ? kTransparencyBytesPerPixel : 0));
        if (transparent && std::uint64_t(f.width) * std::uint64_t(f.height) * 16 > maxStorageBufferBytes(ctx_))
            throw InputError("image size " + std::to_string(f.width) + "x" + std::to_string(f.height) +
                             " with transparency is beyond the raster backend's limit of " +
                             std::to_string(maxStorageBufferBytes(ctx_) / 16) +
                             " pixels (its colour is one storage buffer)");
        const VkPhysicalDeviceLimits& limits = ctx_.properties.limits;
        if (std::uint32_t(f.width) > limits.maxFramebufferWidth ||
            std::uint32_t(f.height) > limits.maxFramebufferHeight)
            throw InputError("image size " + std::to_string(f.width) + "x" + std::to_string(f.height) +
                             " is beyond the device's framebuffer limit of " +
                             std::to_string(limits.maxFramebufferWidth) + "x" +
                             std::to_string(limits.maxFramebufferHeight));
        resizeFrame(std::uint32_t(f.width), std::uint32_t(f.height));
        if (transparent) ensureTransparency();
        std::vector<ItemGpu> items = makeItemsGpu(f, geometry_.itemCount);
        setLights(f);
        createFlatStreams(f);

        std::uint32_t vertices = 0;
        for (const GpuBatch& b : geometry_.batches) vertices += b.vertexCount;
        FrameGpu frame = makeFrameGpu(f, vertices, geometry_.triangleCount);
        vk::uploadBuffer(ctx_, pool_, geometry_.items, items.data(), items.size() * sizeof(ItemGpu));
        vk::uploadBuffer(ctx_, pool_, frame_, &frame, sizeof frame);
        stats.uploadedBytes = items.size() * sizeof(ItemGpu) + lightBytes_ + sizeof frame;
        if (descriptorsDirty_) writeDescriptors();
        prepareDrawPipelines(f);

        vk::submitOnce(ctx_, pool_, [&](VkCommandBuffer cmd) { record(cmd, f, items); });

        for (const vk::PassTime& p : vk::timerRead(timer_, ctx_))
            stats.passes.push_back({p.name, p.ms});
        stats.fastPhongTriangles = stats.fastPhongFallbacks = 0;
        if (usesFastPhong(f)) readFastPhong(ctx_, pool_, fastPhong_, stats);
        stats.workItems = 0;
        stats.attempts = 1;
        stats.batches = geometry_.batches.size();
        stats.setupRanges = 0;
        stats.geometryBytes = geometry_.bytes;
        stats.intermediateBytes = color_.bytes + depth_.bytes + pixels_.size + geometry_.intermediateBytes +
                                  frame_.size + lights_.size;
        for (const vk::Buffer& s : flat_) stats.intermediateBytes += s.size;
        stats.intermediateBytes += fastPhong_.buffer.size + accum_.bytes + accumCopy_.size + layerKeys_.size +
                                   prevKeys_.size;
        stats.deviceBytes = stats.geometryBytes + stats.intermediateBytes;
        return pixels_;
    }

  private:
    static bool isFlat(const FrameParams& f, const DrawRun& run) { return f.shading[run.item] == Shading::Flat; }
    static bool isTransparent(const FrameParams& f, const DrawRun& run) {
        return f.materials[run.item].transparency > 0.0f;
    }

    // A run's pipeline for the opaque pass or a layer draw; a peel draw's
    // needs only the depth and the triangle (constant model, pulled), but
    // takes the same vertex path as its layer draw (flat: the stream), so
    // that both give each fragment the same depth.
    DrawKey keyFor(const FrameParams& f, const DrawRun& run, std::uint32_t layerPass = kOpaqueDraw) const {
        DrawKey k;
        k.layerPass = layerPass;
        k.cull = f.cull;
        if (layerPass == kPeelDraw) {
            k.model = isFlat(f, run) ? kShadingFlat : kShadingConstant;
            k.lighting = 0;
            return k;
        }
        k.model = std::uint32_t(f.shading[run.item]);
        k.interpolation = f.interpolation == Interpolation::Perspective ? kInterpolationPerspective
                                                                         : kInterpolationScreen;
        k.storageLights = needsStorageLights(f) ? VK_TRUE : VK_FALSE;
        k.lightCount = unrolledLightCount(f);
        k.positional = positionalLights(f);
        k.lighting = lightingFeatures(f);
        k.wireframe = f.wireframe ? VK_TRUE : VK_FALSE;
        return k;
    }

    // Which runs a pass draws.
    enum RunFilter { kEveryRun, kSkipTransparent, kTransparentOnly };

    // One draw per run, runs and batches in order: primitive order is
    // triangle order (the depth tie-break). Indexed runs draw indices
    // 3 first .. 3 (first + count) - 1; flat and pulled runs the same vertices.
    // layerFlags: DrawPushGpu::triangle.y (kFirstLayer for the first peel draw).
    void drawRuns(VkCommandBuffer cmd, const FrameParams& f, const std::vector<ItemGpu>& items, RunFilter filter,
                  std::uint32_t layerPass, std::uint32_t layerFlags) {
        VkViewport viewport = {0.0f, 0.0f, float(width_), float(height_), 0.0f, 1.0f};
        VkRect2D scissor = {{0, 0}, {width_, height_}};
        vkCmdSetViewport(cmd, 0, 1, &viewport);
        vkCmdSetScissor(cmd, 0, 1, &scissor);
        VkPipeline bound = VK_NULL_HANDLE;
        for (std::uint32_t b = 0; b < geometry_.batches.size(); ++b) {
            const GpuBatch& batch = geometry_.batches[b];
            if (batch.triangleCount == 0) continue;
            vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout_.layout, 0, 1, &layout_.sets[b], 0,
                                    nullptr);
            vkCmdBindIndexBuffer(cmd, batch.indices.buffer, 0, VK_INDEX_TYPE_UINT32);
            int vertexInput = -1; // 0: positions and normals, 1: flat stream, 2: none (pulled)
            for (const DrawRun& run : batch.runs) {
                if (filter != kEveryRun && isTransparent(f, run) != (filter == kTransparentOnly)) continue;
                const DrawKey key = keyFor(f, run, layerPass);
                VkPipeline pipeline = pipelines_[key.index()];
                if (pipeline != bound) vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline);
                bound = pipeline;
                const int input = pulledDraw(key) ? 2 : isFlat(f, run) ? 1 : 0;
                if (input != vertexInput && input != 2) {
                    VkBuffer buffers[2] = {batch.positions.buffer, batch.normals.buffer};
                    if (input == 1) buffers[0] = flat_[b].buffer;
                    VkDeviceSize offsets[2] = {0, 0};
                    vkCmdBindVertexBuffers(cmd, 0, input == 1 ? 1 : 2, buffers, offsets);
                    vertexInput = input;
                }
                DrawPushGpu push = {items[run.item], glm::uvec4(batch.firstTriangle, layerFlags, 0, 0)};
                vkCmdPushConstants(cmd, layout_.layout, kStages, 0, sizeof push, &push);
                if (input != 0)
                    vkCmdDraw(cmd, 3 * run.count, 1, 3 * run.first, 0);
                else
                    vkCmdDrawIndexed(cmd, 3 * run.count, 1, 3 * run.first, 0, 0);
            }
        }
    }

    // Depth peeling (docs/scene-format.md, "Transparency"), after the opaque
    // pass and its copy into pixels_: kMaxTransparentLayers times, a peel
    // draw of the transparent runs finds each pixel's nearest fragment in
    // front of the opaque depth and behind the last layer (fragment atomics
    // into layerKeys_), and a layer draw blends that fragment into the
    // accumulation; then a compute pass puts the accumulation over pixels_.
    void recordTransparency(VkCommandBuffer cmd, const FrameParams& f, const std::vector<ItemGpu>& items) {
        const VkPipelineStageFlags fragment = VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT;
        for (std::uint32_t k = 0; k < kMaxTransparentLayers; ++k) {
            memoryBarrier(cmd, fragment | VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT,
                          VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_READ_BIT | VK_ACCESS_TRANSFER_WRITE_BIT);
            if (k > 0) { // this layer peels past the last one
                VkBufferCopy copy = {0, 0, layerKeys_.size};
                vkCmdCopyBuffer(cmd, layerKeys_.buffer, prevKeys_.buffer, 1, &copy);
                memoryBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_READ_BIT,
                              VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT);
            }
            vkCmdFillBuffer(cmd, layerKeys_.buffer, 0, VK_WHOLE_SIZE, 0xffffffffu); // no fragment yet
            memoryBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, fragment,
                          VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT);
            VkClearValue clears[2] = {};
            VkRenderPassBeginInfo begin = {VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
            begin.renderPass = k == 0 ? peelFirst_ : peelPass_;
            begin.framebuffer = peelFramebuffer_;
            begin.renderArea = {{0, 0}, {width_, height_}};
            begin.clearValueCount = 2;
            begin.pClearValues = clears; // the accumulation starts at 0: nothing in front, all transmitted
            vkCmdBeginRenderPass(cmd, &begin, VK_SUBPASS_CONTENTS_INLINE);
            drawRuns(cmd, f, items, kTransparentOnly, kPeelDraw, k == 0 ? kFirstLayer : 0u);
            vkCmdEndRenderPass(cmd);
            vk::timerMark(timer_, cmd, "peel");
            begin.renderPass = peelPass_;
            vkCmdBeginRenderPass(cmd, &begin, VK_SUBPASS_CONTENTS_INLINE);
            drawRuns(cmd, f, items, kTransparentOnly, kLayerDraw, 0);
            vkCmdEndRenderPass(cmd);
            vk::timerMark(timer_, cmd, "layer");
        }
        // The accumulation into its buffer, then over the opaque colour (composite.comp).
        VkImageMemoryBarrier toCopy = {VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
        toCopy.srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
        toCopy.dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
        toCopy.oldLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
        toCopy.newLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
        toCopy.srcQueueFamilyIndex = toCopy.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
        toCopy.image = accum_.image;
        toCopy.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
        vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 0,
                             nullptr, 0, nullptr, 1, &toCopy);
        VkBufferImageCopy region = {};
        region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        region.imageExtent = {width_, height_, 1};
        vkCmdCopyImageToBuffer(cmd, accum_.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, accumCopy_.buffer, 1, &region);
        memoryBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                      VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT);
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, composite_.pipeline);
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout_.layout, 0, 1, &layout_.sets[0], 0, nullptr);
        PassPush push = {0, 0, 0, 0, 0, 0, height_};
        vkCmdPushConstants(cmd, layout_.layout, kStages, 0, sizeof push, &push);
        vk::dispatch2D(cmd, composite_, width_, height_);
        memoryBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                      VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_READ_BIT);
        vk::timerMark(timer_, cmd, "composite");
    }

    void record(VkCommandBuffer cmd, const FrameParams& f, const std::vector<ItemGpu>& items) {
        vk::timerBegin(timer_, cmd);

        // Facets, over the flat runs only: the previous frame's vertex fetches
        // from the streams finish before this frame's writes, which are
        // visible to this frame's vertex input.
        bool anyFlat = false;
        for (const GpuBatch& batch : geometry_.batches)
            for (const DrawRun& run : batch.runs) anyFlat = anyFlat || isFlat(f, run);
        if (anyFlat) {
            memoryBarrier(cmd, VK_PIPELINE_STAGE_VERTEX_INPUT_BIT, 0, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, 0);
            vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, facets_.pipeline);
            for (std::uint32_t b = 0; b < geometry_.batches.size(); ++b) {
                bool bound = false;
                for (const DrawRun& run : geometry_.batches[b].runs) {
                    if (!isFlat(f, run)) continue;
                    if (!bound)
                        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout_.layout, 0, 1,
                                                &layout_.sets[b], 0, nullptr);
                    bound = true;
                    vk::Groups1D groups = vk::groups1D(ctx_, facets_, run.count);
                    PassPush push = {run.count, run.first, groups.stride, geometry_.batches[b].firstTriangle, 0};
                    vkCmdPushConstants(cmd, layout_.layout, kStages, 0, sizeof push, &push);
                    vk::dispatch1D(cmd, groups);
                }
            }
            memoryBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                          VK_PIPELINE_STAGE_VERTEX_INPUT_BIT, VK_ACCESS_VERTEX_ATTRIBUTE_READ_BIT);
        }
        vk::timerMark(timer_, cmd, "facets");
        if (usesFastPhong(f)) {
            recordFastPhong(cmd, ctx_, fastPhong_, layout_, geometry_, kStages, VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT);
            vk::timerMark(timer_, cmd, "fastphong");
        }

        VkClearValue clears[2] = {};
        clears[0].color = {{f.background.r, f.background.g, f.background.b, 1.0f}};
        clears[1].depthStencil = {1.0f, 0};
        VkRenderPassBeginInfo begin = {VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
        const bool transparent = hasTransparency(f);
        begin.renderPass = transparent ? renderPassKeep_ : renderPass_; // the layers test against its depth
        begin.framebuffer = framebuffer_;
        begin.renderArea = {{0, 0}, {width_, height_}};
        begin.clearValueCount = 2;
        begin.pClearValues = clears;
        vkCmdBeginRenderPass(cmd, &begin, VK_SUBPASS_CONTENTS_INLINE);
        drawRuns(cmd, f, items, transparent ? kSkipTransparent : kEveryRun, kOpaqueDraw, 0);
        vkCmdEndRenderPass(cmd);
        vk::timerMark(timer_, cmd, "draw");

        // The render pass left the colour image in TRANSFER_SRC_OPTIMAL; rows are tightly packed.
        VkBufferImageCopy region = {};
        region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        region.imageExtent = {width_, height_, 1};
        vkCmdCopyImageToBuffer(cmd, color_.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, pixels_.buffer, 1,
                               &region);
        vk::timerMark(timer_, cmd, "copy");
        if (transparent) recordTransparency(cmd, f, items);
        vk::timerEnd(timer_, cmd);
        // Results are read by copies (staging) or by the host (mapped memory).
        memoryBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT | VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                      VK_ACCESS_TRANSFER_WRITE_BIT | VK_ACCESS_SHADER_WRITE_BIT,
                      VK_PIPELINE_STAGE_TRANSFER_BIT | VK_PIPELINE_STAGE_HOST_BIT,
                      VK_ACCESS_TRANSFER_READ_BIT | VK_ACCESS_HOST_READ_BIT);
    }

    // Creates the pipelines this frame's runs use (once each, kept for later frames).
    void prepareDrawPipelines(const FrameParams& f) {
        const bool transparent = hasTransparency(f);
        for (const GpuBatch& batch : geometry_.batches)
            for (const DrawRun& run : batch.runs)
                for (std::uint32_t pass : {kOpaqueDraw, kPeelDraw, kLayerDraw}) {
                    if ((pass != kOpaqueDraw) != (transparent && isTransparent(f, run))) continue;
                    DrawKey key = keyFor(f, run, pass);
                    VkPipeline& p = pipelines_[key.index()];
                    if (p) continue;
                    p = createDrawPipeline(ctx_, layout_.layout, pass == kOpaqueDraw ? renderPass_ : peelPass_,
                                           pulledDraw(key) ? pull_ : vert_, pass == kPeelDraw ? peelFrag_ : frag_, key);
                }
    }

    // The flat stream of every batch with a flat run this frame (kept for later frames).
    void createFlatStreams(const FrameParams& f) {
        for (std::uint32_t b = 0; b < geometry_.batches.size(); ++b) {
            const GpuBatch& batch = geometry_.batches[b];
            if (flat_[b].buffer) continue;
            bool needed = false;
            for (const DrawRun& run : batch.runs) needed = needed || isFlat(f, run);
            if (!needed) continue;
            vk::createBuffer(flat_[b], ctx_, VkDeviceSize(batch.triangleCount) * kRasterFlatBytes,
                             VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_VERTEX_BUFFER_BIT,
                             vk::MemoryUse::Device);
            descriptorsDirty_ = true;
        }
    }

    void destroyFlatStreams() {
        for (vk::Buffer& s : flat_) vk::destroyBuffer(s, ctx_);
        flat_.clear();
    }

    void resizeFrame(std::uint32_t width, std::uint32_t height) {
        if (width == width_ && height == height_) return;
        vkDeviceWaitIdle(ctx_.device);
        destroyFrame();
        createAttachment(color_, ctx_, kColorFormat,
                         VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                         VK_IMAGE_ASPECT_COLOR_BIT, width, height);
        createAttachment(depth_, ctx_, kDepthFormat, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT,
                         VK_IMAGE_ASPECT_DEPTH_BIT, width, height);
        // A storage buffer too: transparency's composite writes it.
        vk::createBuffer(pixels_, ctx_, VkDeviceSize(width) * height * sizeof(glm::vec4),
                         VK_BUFFER_USAGE_TRANSFER_DST_BIT | VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::Device);
        framebuffer_ = createFramebuffer(renderPass_, color_.view, width, height);
        width_ = width;
        height_ = height;
    }

    // A framebuffer of a colour view and the depth attachment.
    VkFramebuffer createFramebuffer(VkRenderPass pass, VkImageView colour, std::uint32_t width, std::uint32_t height) {
        VkImageView views[2] = {colour, depth_.view};
        VkFramebufferCreateInfo info = {VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
        info.renderPass = pass;
        info.attachmentCount = 2;
        info.pAttachments = views;
        info.width = width;
        info.height = height;
        info.layers = 1;
        VkFramebuffer framebuffer;
        VK_CHECK(vkCreateFramebuffer(ctx_.device, &info, nullptr, &framebuffer));
        return framebuffer;
    }

    void destroyFrame() {
        destroyTransparency();
        if (framebuffer_) vkDestroyFramebuffer(ctx_.device, framebuffer_, nullptr);
        framebuffer_ = VK_NULL_HANDLE;
        destroyAttachment(color_, ctx_);
        destroyAttachment(depth_, ctx_);
        vk::destroyBuffer(pixels_, ctx_);
        width_ = height_ = 0;
    }

    // Transparency's accumulation image (and its buffer copy), framebuffer and
    // key buffers, at the frame's size, made the first time a frame needs them.
    void ensureTransparency() {
        if (peelFramebuffer_) return;
        descriptorsDirty_ = true;
        try {
            createAttachment(accum_, ctx_, kColorFormat,
                             VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                             VK_IMAGE_ASPECT_COLOR_BIT, width_, height_);
            const VkDeviceSize pixels = VkDeviceSize(width_) * height_;
            vk::createBuffer(accumCopy_, ctx_, pixels * 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::Device);
            vk::createBuffer(layerKeys_, ctx_, pixels * 8, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::Device);
            vk::createBuffer(prevKeys_, ctx_, pixels * 8, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::Device);
            peelFramebuffer_ = createFramebuffer(peelPass_, accum_.view, width_, height_);
        } catch (...) {
            destroyTransparency();
            throw;
        }
    }

    void destroyTransparency() {
        if (peelFramebuffer_) vkDestroyFramebuffer(ctx_.device, peelFramebuffer_, nullptr);
        peelFramebuffer_ = VK_NULL_HANDLE;
        destroyAttachment(accum_, ctx_);
        for (vk::Buffer* b : {&accumCopy_, &layerKeys_, &prevKeys_}) vk::destroyBuffer(*b, ctx_);
        descriptorsDirty_ = true;
    }

    // Lights: the storage buffer, which the facet pass and the draws for
    // more than kMaxUniformLights lights read as such and the other draws
    // through its texel view. No uniform array: no draw reads it.
    void setLights(const FrameParams& f) {
        if (uploadLights(ctx_, pool_, lights_, f, lightBytes_)) descriptorsDirty_ = true;
    }

    void writeDescriptors() {
        for (std::uint32_t s = 0; s < geometry_.batches.size(); ++s) {
            const GpuBatch& batch = geometry_.batches[s];
            std::array<const vk::Buffer*, kRasterBindings> b{};
            b.fill(&batch.triangles); // the unused bindings
            b[kBindingFrame] = &frame_;
            b[kBindingPositions] = &batch.positions;
            b[kBindingNormals] = &batch.normals;
            b[kBindingTriangles] = &batch.triangles;
            b[kBindingItems] = &geometry_.items;
            b[kBindingLights] = &lights_;
            b[kBindingLightsTexels] = &lights_;
            b[kBindingFaceColor] = flat_[s].buffer ? &flat_[s] : &batch.triangles;
            b[kBindingUniformLights] = &frame_; // unread (constant 11): a placeholder uniform buffer
            b[kBindingFastPhong] = &fastPhong_.buffer;
            if (peelFramebuffer_) { // transparency's buffers; the composite writes pixels_
                b[kBindingAccum] = &accumCopy_;
                b[kBindingLayerKeys] = &layerKeys_;
                b[kBindingPrevKeys] = &prevKeys_;
                b[kBindingColor] = &pixels_;
            }
            vk::writeDescriptors(ctx_, layout_, s, b);
        }
        descriptorsDirty_ = false;
    }

    void destroy() {
        if (ctx_.device) vkDeviceWaitIdle(ctx_.device);
        destroyFrame();
        destroyFlatStreams();
        for (vk::Buffer* b : {&frame_, &lights_})
            vk::destroyBuffer(*b, ctx_);
        destroyGeometry(geometry_, ctx_);
        vk::destroyTimer(timer_, ctx_);
        for (auto& [index, p] : pipelines_)
            if (p) vkDestroyPipeline(ctx_.device, p, nullptr);
        pipelines_.clear();
        for (VkRenderPass p : {renderPass_, renderPassKeep_, peelFirst_, peelPass_})
            if (p) vkDestroyRenderPass(ctx_.device, p, nullptr);
        renderPassKeep_ = peelFirst_ = peelPass_ = VK_NULL_HANDLE;
        if (peelFrag_) vkDestroyShaderModule(ctx_.device, peelFrag_, nullptr);
        peelFrag_ = VK_NULL_HANDLE;
        vk::destroyProgram(composite_, ctx_);
        if (vert_) vkDestroyShaderModule(ctx_.device, vert_, nullptr);
        if (pull_) vkDestroyShaderModule(ctx_.device, pull_, nullptr);
        if (frag_) vkDestroyShaderModule(ctx_.device, frag_, nullptr);
        renderPass_ = VK_NULL_HANDLE;
        vert_ = pull_ = frag_ = VK_NULL_HANDLE;
        vk::destroyProgram(facets_, ctx_);
        destroyFastPhong(fastPhong_, ctx_);
        vk::destroyPipelineLayout(layout_, ctx_);
        if (pool_) vkDestroyCommandPool(ctx_.device, pool_, nullptr);
        pool_ = VK_NULL_HANDLE;
    }

    vk::Context& ctx_;
    SplitOptions split_;
    VkCommandPool pool_ = VK_NULL_HANDLE;
    vk::PipelineLayout layout_;
    vk::Program facets_;
    FastPhongPass fastPhong_;
    VkShaderModule vert_ = VK_NULL_HANDLE, pull_ = VK_NULL_HANDLE, frag_ = VK_NULL_HANDLE;
    VkRenderPass renderPass_ = VK_NULL_HANDLE;
    // Transparency: the opaque pass keeping its depth, the peel and layer
    // draws' pass (the first clears the accumulation), peel.frag, the composite.
    VkRenderPass renderPassKeep_ = VK_NULL_HANDLE, peelFirst_ = VK_NULL_HANDLE, peelPass_ = VK_NULL_HANDLE;
    VkShaderModule peelFrag_ = VK_NULL_HANDLE;
    vk::Program composite_;
    VkFramebuffer peelFramebuffer_ = VK_NULL_HANDLE; // accumulation and depth, once a frame has transparency
    Attachment accum_;
    vk::Buffer accumCopy_, layerKeys_, prevKeys_;
    std::unordered_map<std::size_t, VkPipeline> pipelines_; // by DrawKey::index(); created on first use
    VkFramebuffer framebuffer_ = VK_NULL_HANDLE;
    Attachment color_, depth_;
    vk::Timer timer_;
    GpuGeometry geometry_;
    std::vector<vk::Buffer> flat_; // per batch: the flat stream (draw.h), once a frame has flat items
    vk::Buffer frame_, lights_;
    vk::Buffer pixels_; // the colour image copied out: width * height vec4, row 0 first
    std::uint32_t width_ = 0, height_ = 0;
    std::size_t lightBytes_ = 0;
    bool descriptorsDirty_ = true;
};

} // namespace

std::unique_ptr<BackendImpl> createRasterBackend(vk::Context& ctx, const SplitOptions& split) {
    return std::make_unique<RasterBackend>(ctx, split);
}

} // namespace vkshade

#include "program.h"

#include <algorithm>
#include <stdexcept>
#include <vector>

#include "check.h"

namespace vk {
namespace {

void destroyViews(PipelineLayout& pl, const Context& ctx) {
    for (std::vector<VkBufferView>& set : pl.views)
        for (VkBufferView& v : set) {
            if (v) vkDestroyBufferView(ctx.device, v, nullptr);
            v = VK_NULL_HANDLE;
        }
}

// Bytes of one texel of the formats texel bindings use.
VkDeviceSize texelBytes(VkFormat format) {
    switch (format) {
    case VK_FORMAT_R32_UINT: return 4;
    case VK_FORMAT_R32G32_UINT: return 8;
    case VK_FORMAT_R32G32B32A32_UINT:
    case VK_FORMAT_R32G32B32A32_SFLOAT: return 16;
    default: throw std::logic_error("texel binding: unsupported view format");
    }
}

} // namespace

void createPipelineLayout(PipelineLayout& pl, const Context& ctx, std::span<const BindingType> bindings,
                          VkShaderStageFlags stages, std::uint32_t pushConstantSize) {
    std::vector<VkDescriptorSetLayoutBinding> b(bindings.size());
    for (std::uint32_t i = 0; i < bindings.size(); ++i) b[i] = {i, bindings[i].type, 1, stages, nullptr};
    VkDescriptorSetLayoutCreateInfo setInfo = {VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    setInfo.bindingCount = std::uint32_t(b.size());
    setInfo.pBindings = b.data();
    VK_CHECK(vkCreateDescriptorSetLayout(ctx.device, &setInfo, nullptr, &pl.setLayout));

    VkPushConstantRange range = {stages, 0, pushConstantSize};
    VkPipelineLayoutCreateInfo layoutInfo = {VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    layoutInfo.setLayoutCount = 1;
    layoutInfo.pSetLayouts = &pl.setLayout;
    layoutInfo.pushConstantRangeCount = pushConstantSize ? 1 : 0;
    layoutInfo.pPushConstantRanges = &range;
    VK_CHECK(vkCreatePipelineLayout(ctx.device, &layoutInfo, nullptr, &pl.layout));

    for (const BindingType& t : bindings) {
        pl.types.push_back(t.type);
        pl.texelFormats.push_back(t.texelFormat);
    }
    pl.pushConstantSize = pushConstantSize;
    allocateSets(pl, ctx, 1);
}

void allocateSets(PipelineLayout& pl, const Context& ctx, std::uint32_t count) {
    if (count == 0) throw std::logic_error("allocateSets: at least one set");
    destroyViews(pl, ctx);
    if (pl.pool) vkDestroyDescriptorPool(ctx.device, pl.pool, nullptr);
    pl.pool = VK_NULL_HANDLE;
    pl.sets.clear();
    std::vector<VkDescriptorPoolSize> sizes;
    for (VkDescriptorType t : pl.types) {
        auto same = [&](const VkDescriptorPoolSize& s) { return s.type == t; };
        auto it = std::find_if(sizes.begin(), sizes.end(), same);
        if (it == sizes.end()) it = sizes.insert(sizes.end(), {t, 0});
        it->descriptorCount += count;
    }
    VkDescriptorPoolCreateInfo poolInfo = {VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    poolInfo.maxSets = count;
    poolInfo.poolSizeCount = std::uint32_t(sizes.size());
    poolInfo.pPoolSizes = sizes.data();
    VK_CHECK(vkCreateDescriptorPool(ctx.device, &poolInfo, nullptr, &pl.pool));

    std::vector<VkDescriptorSetLayout> layouts(count, pl.setLayout);
    VkDescriptorSetAllocateInfo alloc = {VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    alloc.descriptorPool = pl.pool;
    alloc.descriptorSetCount = count;
    alloc.pSetLayouts = layouts.data();
    std::vector<VkDescriptorSet> sets(count);
    VK_CHECK(vkAllocateDescriptorSets(ctx.device, &alloc, sets.data()));
    pl.sets = std::move(sets);
    pl.views.assign(count, std::vector<VkBufferView>(pl.types.size(), VK_NULL_HANDLE));
}

void destroyPipelineLayout(PipelineLayout& pl, const Context& ctx) {
    destroyViews(pl, ctx);
    if (pl.pool) vkDestroyDescriptorPool(ctx.device, pl.pool, nullptr);
    if (pl.layout) vkDestroyPipelineLayout(ctx.device, pl.layout, nullptr);
    if (pl.setLayout) vkDestroyDescriptorSetLayout(ctx.device, pl.setLayout, nullptr);
    pl = {};
}

bool writeDescriptors(const Context& ctx, PipelineLayout& pl, std::uint32_t set,
                      std::span<const Buffer* const> buffers) {
    if (buffers.size() != pl.types.size() || set >= pl.sets.size())
        throw std::logic_error("writeDescriptors: every binding of an existing set must be given a buffer");
    std::vector<VkDescriptorBufferInfo> infos(buffers.size());
    std::vector<VkWriteDescriptorSet> writes(buffers.size());
    std::vector<VkBufferView>& views = pl.views[set];
    bool whole = true;
    for (std::uint32_t i = 0; i < buffers.size(); ++i) {
        writes[i] = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
        writes[i].dstSet = pl.sets[set];
        writes[i].dstBinding = i;
        writes[i].descriptorCount = 1;
        writes[i].descriptorType = pl.types[i];
        if (pl.types[i] == VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER) {
            // At most maxTexelBufferElements texels, a whole number of them.
            const VkDeviceSize texel = texelBytes(pl.texelFormats[i]);
            const VkDeviceSize texels =
                std::min<VkDeviceSize>(buffers[i]->size / texel, ctx.properties.limits.maxTexelBufferElements);
            if (texels == 0) throw std::logic_error("writeDescriptors: a texel binding's buffer holds no texel");
            whole = whole && texels * texel == buffers[i]->size;
            if (views[i]) vkDestroyBufferView(ctx.device, views[i], nullptr);
            views[i] = VK_NULL_HANDLE;
            VkBufferViewCreateInfo info = {VK_STRUCTURE_TYPE_BUFFER_VIEW_CREATE_INFO};
            info.buffer = buffers[i]->buffer;
            info.format = pl.texelFormats[i];
            info.range = texels * texel;
            VK_CHECK(vkCreateBufferView(ctx.device, &info, nullptr, &views[i]));
            writes[i].pTexelBufferView = &views[i];
        } else {
            infos[i] = {buffers[i]->buffer, 0, VK_WHOLE_SIZE};
            writes[i].pBufferInfo = &infos[i];
        }
    }
    vkUpdateDescriptorSets(ctx.device, std::uint32_t(writes.size()), writes.data(), 0, nullptr);
    return whole;
}

VkShaderModule createShaderModule(const Context& ctx, std::span<const std::uint32_t> spirv) {
    VkShaderModuleCreateInfo info = {VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    info.codeSize = spirv.size_bytes();
    info.pCode = spirv.data();
    VkShaderModule module;
    VK_CHECK(vkCreateShaderModule(ctx.device, &info, nullptr, &module));
    return module;
}

void createComputeProgram(Program& p, const Context& ctx, const PipelineLayout& layout,
                          std::span<const std::uint32_t> spirv, std::uint32_t localSizeX, std::uint32_t localSizeY,
                          std::span<const std::uint32_t> specConstants,
                          std::span<const std::pair<std::uint32_t, std::uint32_t>> byId) {
    for (auto [id, value] : byId)
        if (id < 2 + specConstants.size()) throw std::logic_error("createComputeProgram: constant set twice");
    p.module = createShaderModule(ctx, spirv);
    p.localSizeX = localSizeX;
    p.localSizeY = localSizeY;

    std::vector<std::uint32_t> values = {localSizeX, localSizeY};
    values.insert(values.end(), specConstants.begin(), specConstants.end());
    std::vector<VkSpecializationMapEntry> entries(values.size());
    for (std::uint32_t i = 0; i < values.size(); ++i) entries[i] = {i, i * 4, 4};
    for (auto [id, value] : byId) {
        entries.push_back({id, std::uint32_t(values.size() * 4), 4});
        values.push_back(value);
    }
    VkSpecializationInfo spec = {std::uint32_t(entries.size()), entries.data(), values.size() * 4, values.data()};

    VkComputePipelineCreateInfo info = {VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
    info.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
    info.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
    info.stage.module = p.module;
    info.stage.pName = "main";
    info.stage.pSpecializationInfo = &spec;
    info.layout = layout.layout;
    VK_CHECK(vkCreateComputePipelines(ctx.device, VK_NULL_HANDLE, 1, &info, nullptr, &p.pipeline));
}

void destroyProgram(Program& p, const Context& ctx) {
    if (p.pipeline) vkDestroyPipeline(ctx.device, p.pipeline, nullptr);
    if (p.module) vkDestroyShaderModule(ctx.device, p.module, nullptr);
    p = {};
}

Groups1D groups1D(const Context& ctx, const Program& p, std::uint64_t count) {
    if (count == 0) return {};
    std::uint64_t groups = (count + p.localSizeX - 1) / p.localSizeX;
    std::uint64_t x = std::min<std::uint64_t>(groups, ctx.properties.limits.maxComputeWorkGroupCount[0]);
    std::uint64_t y = (groups + x - 1) / x;
    if (y > ctx.properties.limits.maxComputeWorkGroupCount[1])
        throw std::length_error("dispatch of " + std::to_string(count) + " invocations exceeds the device's limits");
    return {std::uint32_t(x), std::uint32_t(y), std::uint32_t(x * p.localSizeX)};
}

void dispatch1D(VkCommandBuffer cmd, const Groups1D& g) {
    if (g.x) vkCmdDispatch(cmd, g.x, g.y, 1);
}

void dispatch2D(VkCommandBuffer cmd, const Program& p, std::uint32_t width, std::uint32_t height) {
    vkCmdDispatch(cmd, (width + p.localSizeX - 1) / p.localSizeX, (height + p.localSizeY - 1) / p.localSizeY, 1);
}

} // namespace vk

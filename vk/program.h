// Compute programs: one SPIR-V module and pipeline per pass, all sharing one
// descriptor set layout of storage/uniform buffers (and uniform texel buffer
// views of some of them) and one push-constant range.
#pragma once

#include <cstdint>
#include <span>
#include <utility>
#include <vector>
#include <vulkan/vulkan.h>

#include "buffer.h"
#include "context.h"

namespace vk {

struct PipelineLayout {
    VkDescriptorSetLayout setLayout = VK_NULL_HANDLE;
    VkPipelineLayout layout = VK_NULL_HANDLE;
    VkDescriptorPool pool = VK_NULL_HANDLE;
    std::vector<VkDescriptorSet> sets; // one per geometry batch
    std::vector<VkDescriptorType> types;
    std::vector<VkFormat> texelFormats; // per binding: the view format of a uniform texel buffer
    std::vector<std::vector<VkBufferView>> views; // per set: the views its texel bindings point at
    std::uint32_t pushConstantSize = 0;
};

// A binding of the set layout: a uniform or storage buffer, or a uniform texel
// buffer (a view of a buffer in `texelFormat`).
struct BindingType {
    VkDescriptorType type = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    VkFormat texelFormat = VK_FORMAT_UNDEFINED;
};

// bindings[i] is the descriptor type at binding i (one descriptor each), visible
// to the stages given; one descriptor set is allocated for it.
void createPipelineLayout(PipelineLayout& pl, const Context& ctx, std::span<const BindingType> bindings,
                          VkShaderStageFlags stages, std::uint32_t pushConstantSize);
void destroyPipelineLayout(PipelineLayout& pl, const Context& ctx);

// Replaces the layout's descriptor sets with `count` fresh ones (count >= 1).
// No set may be in use by pending GPU work.
void allocateSets(PipelineLayout& pl, const Context& ctx, std::uint32_t count);

// Points binding i of set `set` at buffers[i] (whole buffer; a texel binding
// at a new view of it, which covers as much of it as the device's
// maxTexelBufferElements allows). Every binding must be given; a texel
// binding's buffer needs VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT. The set
// must not be in use by pending GPU work. Returns whether every view covers
// its whole buffer.
bool writeDescriptors(const Context& ctx, PipelineLayout& pl, std::uint32_t set,
                      std::span<const Buffer* const> buffers);

struct Program {
    VkShaderModule module = VK_NULL_HANDLE;
    VkPipeline pipeline = VK_NULL_HANDLE;
    std::uint32_t localSizeX = 1, localSizeY = 1;
};

VkShaderModule createShaderModule(const Context& ctx, std::span<const std::uint32_t> spirv);

// A compute pipeline whose workgroup size comes from specialization constants
// 0 and 1 (local_size_x_id = 0, local_size_y_id = 1); specConstants[k] sets id 2 + k,
// and each (id, value) of `byId` the constant of that id (one the shader may not have).
void createComputeProgram(Program& p, const Context& ctx, const PipelineLayout& layout,
                          std::span<const std::uint32_t> spirv, std::uint32_t localSizeX, std::uint32_t localSizeY,
                          std::span<const std::uint32_t> specConstants = {},
                          std::span<const std::pair<std::uint32_t, std::uint32_t>> byId = {});
void destroyProgram(Program& p, const Context& ctx);

// Enough workgroups to cover count invocations along x, folded into y when
// the count exceeds the device's limit. Shaders rebuild the linear index as
// globalInvocation.x + globalInvocation.y * stride.
struct Groups1D {
    std::uint32_t x = 0, y = 0;
    std::uint32_t stride = 0; // invocations per row of workgroups: x * localSizeX
};
Groups1D groups1D(const Context& ctx, const Program& p, std::uint64_t count);
void dispatch1D(VkCommandBuffer cmd, const Groups1D& g);

// Dispatches ceil(width / localSizeX) x ceil(height / localSizeY) workgroups.
void dispatch2D(VkCommandBuffer cmd, const Program& p, std::uint32_t width, std::uint32_t height);

} // namespace vk

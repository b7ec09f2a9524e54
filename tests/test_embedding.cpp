// vkshade as a render backend inside an application: the application creates
// its own instance, device and image, lends them to vkshade, renders frames
// with changing camera and lights into its image, and reads the pixels itself.
#include <cstring>
#include <vector>

#include <gtest/gtest.h>
#include <vulkan/vulkan.h>

#include "app_device.h"
#include "gpu.h"

namespace vkshade::test {
namespace {

// Every test runs with both backends: an application may embed either.
class App : public AppDevice, public ::testing::WithParamInterface<Backend> {
protected:
    // The options of a renderer on the application's device, with the test's backend.
    RendererOptions lentDevice() const {
        RendererOptions options;
        options.backend = GetParam();
        options.external = ExternalDevice{instance, physical, device, 0, 0};
        return options;
    }
};

constexpr int kW = 96, kH = 72;

Scene embeddedScene() {
    Scene s = basicScene(kW, kH, {0.0f, 0.5f, 3.0f});
    addObject(s, Shading::Phong);
    return s;
}

Geometry torusGeometry(const Scene& scene) {
    return buildGeometry(scene, std::vector<Mesh>{meshOf(makeTorus(0.8f, 0.3f, 24, 12))});
}

TEST_P(App, RendersFramesIntoTheApplicationsImage) {
    // The application's image and a host-visible buffer it reads the image through.
    VkImageCreateInfo ici = {VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
    ici.imageType = VK_IMAGE_TYPE_2D;
    ici.format = VK_FORMAT_R32G32B32A32_SFLOAT;
    ici.extent = {kW, kH, 1};
    ici.mipLevels = ici.arrayLayers = 1;
    ici.samples = VK_SAMPLE_COUNT_1_BIT;
    ici.tiling = VK_IMAGE_TILING_OPTIMAL;
    ici.usage = VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
    VkImage image;
    APP_CHECK(vkCreateImage(device, &ici, nullptr, &image));
    VkMemoryRequirements ireq;
    vkGetImageMemoryRequirements(device, image, &ireq);
    VkDeviceMemory imageMemory = allocate(ireq, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
    APP_CHECK(vkBindImageMemory(device, image, imageMemory, 0));

    const VkDeviceSize bytes = VkDeviceSize(kW) * kH * 16;
    VkBufferCreateInfo bci = {VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    bci.size = bytes;
    bci.usage = VK_BUFFER_USAGE_TRANSFER_DST_BIT;
    VkBuffer readback;
    APP_CHECK(vkCreateBuffer(device, &bci, nullptr, &readback));
    VkMemoryRequirements breq;
    vkGetBufferMemoryRequirements(device, readback, &breq);
    VkDeviceMemory readbackMemory =
        allocate(breq, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
    APP_CHECK(vkBindBufferMemory(device, readback, readbackMemory, 0));
    void* mapped = nullptr;
    APP_CHECK(vkMapMemory(device, readbackMemory, 0, VK_WHOLE_SIZE, 0, &mapped));

    VkFenceCreateInfo fi = {VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    VkFence fence;
    APP_CHECK(vkCreateFence(device, &fi, nullptr, &fence));
    VkSemaphoreCreateInfo si = {VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
    VkSemaphore rendered;
    APP_CHECK(vkCreateSemaphore(device, &si, nullptr, &rendered));
    VkCommandBufferAllocateInfo cai = {VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    cai.commandPool = pool;
    cai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    cai.commandBufferCount = 1;
    VkCommandBuffer cmd;
    APP_CHECK(vkAllocateCommandBuffers(device, &cai, &cmd));

    {
        Renderer renderer(lentDevice());
        Scene scene = embeddedScene();
        Geometry geometry = buildGeometry(scene, std::vector<Mesh>{meshOf(makeSphere(1.0f, 16, 32))});
        renderer.upload(geometry);
        const std::size_t uploaded = renderer.geometryBytesUploaded();

        std::vector<glm::vec4> previous;
        VkImageLayout layout = VK_IMAGE_LAYOUT_UNDEFINED;
        for (int frame = 0; frame < 4; ++frame) {
            // Camera and light move every frame; the geometry stays where it was uploaded.
            scene.camera.eye = glm::vec3(std::sin(0.4f * frame) * 3.0f, 0.5f, std::cos(0.4f * frame) * 3.0f);
            scene.lights[0].position = glm::vec3(2.0f - frame, 4.0f, 3.0f);
            FrameParams params = frameFromScene(scene, geometry);

            FrameSync sync;
            sync.signal = {rendered};
            renderer.renderToImage(params, image, layout, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, sync);
            layout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;

            // The application's own work waits on vkshade's semaphore: copy the image out.
            VkCommandBufferBeginInfo begin = {VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
            APP_CHECK(vkBeginCommandBuffer(cmd, &begin));
            VkBufferImageCopy region = {};
            region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
            region.imageExtent = {kW, kH, 1};
            vkCmdCopyImageToBuffer(cmd, image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback, 1, &region);
            VkMemoryBarrier toHost = {VK_STRUCTURE_TYPE_MEMORY_BARRIER};
            toHost.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
            toHost.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
            vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &toHost, 0,
                                 nullptr, 0, nullptr);
            APP_CHECK(vkEndCommandBuffer(cmd));
            VkPipelineStageFlags stage = VK_PIPELINE_STAGE_TRANSFER_BIT;
            VkSubmitInfo submit = {VK_STRUCTURE_TYPE_SUBMIT_INFO};
            submit.waitSemaphoreCount = 1;
            submit.pWaitSemaphores = &rendered;
            submit.pWaitDstStageMask = &stage;
            submit.commandBufferCount = 1;
            submit.pCommandBuffers = &cmd;
            APP_CHECK(vkQueueSubmit(queue, 1, &submit, fence));
            APP_CHECK(vkWaitForFences(device, 1, &fence, VK_TRUE, UINT64_MAX));
            APP_CHECK(vkResetFences(device, 1, &fence));

            std::vector<glm::vec4> pixels(std::size_t(kW) * kH);
            std::memcpy(pixels.data(), mapped, bytes);
            // The same frame read back by vkshade itself: bit-identical.
            Image expected = renderer.render(params);
            ASSERT_EQ(expected.pixels.size(), pixels.size());
            EXPECT_EQ(std::memcmp(expected.pixels.data(), pixels.data(), bytes), 0) << "frame " << frame;
            Image asImage{kW, kH, pixels};
            EXPECT_GT(countNonBackground(asImage, scene.background), 1000u) << "frame " << frame;
            if (!previous.empty()) {
                EXPECT_NE(std::memcmp(previous.data(), pixels.data(), bytes), 0);
            }
            previous = pixels;
        }
        EXPECT_EQ(renderer.geometryBytesUploaded(), uploaded); // no geometry re-uploaded
    }

    vkDestroySemaphore(device, rendered, nullptr);
    vkDestroyFence(device, fence, nullptr);
    vkDestroyBuffer(device, readback, nullptr);
    vkFreeMemory(device, readbackMemory, nullptr);
    vkDestroyImage(device, image, nullptr);
    vkFreeMemory(device, imageMemory, nullptr);
}

TEST_P(App, RendersIntoTheApplicationsBufferWithAFence) {
    const VkDeviceSize bytes = VkDeviceSize(kW) * kH * 16, offset = 256;
    VkBufferCreateInfo bci = {VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    bci.size = bytes + offset;
    bci.usage = VK_BUFFER_USAGE_TRANSFER_DST_BIT;
    VkBuffer buffer;
    APP_CHECK(vkCreateBuffer(device, &bci, nullptr, &buffer));
    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(device, buffer, &req);
    VkDeviceMemory memory = allocate(req, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
    APP_CHECK(vkBindBufferMemory(device, buffer, memory, 0));
    VkFenceCreateInfo fi = {VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    VkFence fence;
    APP_CHECK(vkCreateFence(device, &fi, nullptr, &fence));
    {
        Renderer renderer(lentDevice());
        Scene scene = embeddedScene();
        Geometry geometry = torusGeometry(scene);
        renderer.upload(geometry);
        FrameParams params = frameFromScene(scene, geometry);
        FrameSync sync;
        sync.fence = fence;
        renderer.renderToBuffer(params, buffer, offset, sync);
        APP_CHECK(vkWaitForFences(device, 1, &fence, VK_TRUE, UINT64_MAX));
        void* mapped = nullptr;
        APP_CHECK(vkMapMemory(device, memory, 0, VK_WHOLE_SIZE, 0, &mapped));
        Image expected = renderer.render(params);
        EXPECT_EQ(std::memcmp(static_cast<char*>(mapped) + offset, expected.pixels.data(), bytes), 0);
        vkUnmapMemory(device, memory);
    }
    vkDestroyFence(device, fence, nullptr);
    vkDestroyBuffer(device, buffer, nullptr);
    vkFreeMemory(device, memory, nullptr);
}

// A stream of frames read back into one image: the same pixels as a fresh
// image each time, in the same storage while the size stays (a smaller size
// too, which the storage holds), the image's size following the frame's.
TEST_P(App, ReadsFramesBackIntoTheCallersImage) {
    Renderer renderer(lentDevice());
    Scene scene = embeddedScene();
    Geometry geometry = torusGeometry(scene);
    renderer.upload(geometry);
    Image out;
    const glm::vec4* storage = nullptr;
    for (int frame = 0; frame < 3; ++frame) {
        SCOPED_TRACE("frame " + std::to_string(frame));
        scene.camera.eye = {0.4f * float(frame), 0.5f, 3.0f};
        if (frame == 2) {
            scene.width = kW / 2;
            scene.height = kH / 2;
        }
        const FrameParams params = frameFromScene(scene, geometry);
        renderer.render(params, out);
        const Image expected = renderer.render(params);
        EXPECT_EQ(out.width, scene.width);
        EXPECT_EQ(out.height, scene.height);
        ASSERT_EQ(out.pixels.size(), expected.pixels.size());
        EXPECT_EQ(std::memcmp(out.pixels.data(), expected.pixels.data(), out.pixels.size() * sizeof(glm::vec4)), 0);
        EXPECT_GT(countNonBackground(out, scene.background), 100u);
        if (frame > 0) {
            EXPECT_EQ(out.pixels.data(), storage) << "the image's storage was replaced";
        }
        storage = out.pixels.data();
    }
}

INSTANTIATE_TEST_SUITE_P(Backends, App, ::testing::Values(Backend::Compute, Backend::Raster),
                         [](const auto& info) { return std::string(toString(info.param)); });

} // namespace
} // namespace vkshade::test

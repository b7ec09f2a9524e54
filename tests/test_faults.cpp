// Faults the driver reports: a failed device-memory allocation and a lost
// device, injected at every point where vkshade allocates or submits
// (VKSHADE_FAULT, vk/context.h). Each must reach the caller as a RenderError
// that says what happened; nothing may leak (the application's device is
// destroyed after the test, and the validation layer names every object left
// alive); and after a failed allocation the same Renderer must render
// correctly again, as an application that frees memory and retries expects.
#include <cstdlib>
#include <cstring>
#include <optional>
#include <string>

#include "app_device.h"
#include "gpu.h"

namespace vkshade::test {
namespace {

struct Faults : AppDevice {
    void TearDown() override {
        ::unsetenv("VKSHADE_FAULT");
        AppDevice::TearDown();
    }

    // split: caps that force several geometry batches and, in the compute
    // backend, work-list overflows that grow the list and split setup ranges.
    RendererOptions options(Backend backend, bool staging, bool split = false) const {
        RendererOptions o;
        o.backend = backend;
        o.external = ExternalDevice{instance, physical, device, 0, 0};
        o.forceStaging = staging;
        if (split) {
            o.maxBatchTriangles = 150;
            o.maxWorkItems = 1;
        }
        return o;
    }
};

struct Frames {
    Scene scene;
    Geometry geometry;
    FrameParams a, b; // two sizes: the second frame reallocates the per-pixel buffers
};

Frames frames() {
    Frames f;
    f.scene = basicScene(64, 48, {0.4f, 0.6f, 2.6f});
    addObject(f.scene, Shading::Phong);
    addObject(f.scene, Shading::Flat, {0.2f, 0.6f, 0.3f});
    addObject(f.scene, Shading::Gouraud, {0.5f, 0.5f, 0.6f});
    f.scene.objects[1].transform.translate = {0.6f, 0.0f, 0.8f};
    f.scene.objects[2].transform.translate = {0.0f, 0.0f, -6.0f}; // a backdrop of big triangles (tile work)
    f.geometry = buildGeometry(f.scene, std::vector<Mesh>{meshOf(makeSphere(1.0f, 10, 20)),
                                                          meshOf(makeTorus(0.5f, 0.2f, 8, 6)),
                                                          meshOf(makeSphere(4.0f, 3, 6))});
    f.a = frameFromScene(f.scene, f.geometry);
    f.b = f.a;
    f.b.width = 80;
    f.b.height = 40;
    return f;
}

bool same(const Image& x, const Image& y) {
    return x.pixels.size() == y.pixels.size() &&
           std::memcmp(x.pixels.data(), y.pixels.data(), x.pixels.size() * sizeof(glm::vec4)) == 0;
}

// Upload, two frames of different sizes and a copy into an application buffer.
void renderAll(Renderer& r, const Frames& f, Image& a, Image& b) {
    r.upload(f.geometry);
    a = r.render(f.a);
    b = r.render(f.b);
}

void sweepAllocations(Faults& t, Backend backend, bool staging, bool split = false) {
    const Frames f = frames();
    Image expectA, expectB;
    {
        Renderer clean(t.options(backend, staging, split));
        renderAll(clean, f, expectA, expectB);
        if (split) {
            EXPECT_GT(clean.stats().batches, 2u);
            if (backend == Backend::Compute) {
                EXPECT_GT(clean.stats().setupRanges, clean.stats().batches);
            }
        }
    }
    int fired = 0;
    for (int n = 1; n < 500; ++n) {
        ::setenv("VKSHADE_FAULT", ("alloc:" + std::to_string(n)).c_str(), 1);
        std::optional<Renderer> r;
        Image a, b;
        bool failed = false;
        try {
            r.emplace(t.options(backend, staging, split));
            renderAll(*r, f, a, b);
        } catch (const RenderError& e) {
            failed = true;
            const std::string what = e.what();
            EXPECT_NE(what.find("VK_ERROR_OUT_OF_DEVICE_MEMORY"), std::string::npos) << "allocation " << n << ": " << what;
            EXPECT_NE(what.find("out of memory"), std::string::npos) << what;
            EXPECT_EQ(what.find('\n'), std::string::npos) << "one line: " << what;
        }
        ::unsetenv("VKSHADE_FAULT");
        if (!failed) { // n is past the last allocation: the sweep is complete
            EXPECT_TRUE(same(a, expectA));
            EXPECT_TRUE(same(b, expectB));
            break;
        }
        ++fired;
        if (r) { // the Renderer survived: it must work again once memory is there
            renderAll(*r, f, a, b);
            EXPECT_TRUE(same(a, expectA)) << "after the failed allocation " << n;
            EXPECT_TRUE(same(b, expectB)) << "after the failed allocation " << n;
        }
    }
    EXPECT_GT(fired, 8) << "the sweep should meet every allocation of a renderer";
    ::testing::Test::RecordProperty("allocations", fired);
}

TEST_F(Faults, EveryFailedAllocationIsReportedAndRecoverableCompute) { sweepAllocations(*this, Backend::Compute, false); }
TEST_F(Faults, EveryFailedAllocationIsReportedAndRecoverableComputeStaging) {
    sweepAllocations(*this, Backend::Compute, true);
}
TEST_F(Faults, EveryFailedAllocationIsReportedAndRecoverableRaster) { sweepAllocations(*this, Backend::Raster, false); }
TEST_F(Faults, EveryFailedAllocationIsReportedAndRecoverableComputeSplit) {
    sweepAllocations(*this, Backend::Compute, false, true);
}
TEST_F(Faults, EveryFailedAllocationIsReportedAndRecoverableRasterSplit) {
    sweepAllocations(*this, Backend::Raster, false, true);
}

void sweepDeviceLoss(Faults& t, Backend backend) {
    const Frames f = frames();
    int fired = 0;
    for (int n = 1; n < 500; ++n) {
        ::setenv("VKSHADE_FAULT", ("lost:" + std::to_string(n)).c_str(), 1);
        bool failed = false;
        try {
            Renderer r(t.options(backend, false));
            Image a, b;
            renderAll(r, f, a, b);
            // And a frame into the application's buffer (its own submission).
            VkBufferCreateInfo bci = {VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
            bci.size = VkDeviceSize(f.a.width) * f.a.height * 16;
            bci.usage = VK_BUFFER_USAGE_TRANSFER_DST_BIT;
            VkBuffer buffer;
            ASSERT_EQ(vkCreateBuffer(t.device, &bci, nullptr, &buffer), VK_SUCCESS);
            VkMemoryRequirements req;
            vkGetBufferMemoryRequirements(t.device, buffer, &req);
            VkDeviceMemory memory = t.allocate(req, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
            vkBindBufferMemory(t.device, buffer, memory, 0);
            try {
                r.renderToBuffer(f.a, buffer, 0, FrameSync{});
                vkDeviceWaitIdle(t.device);
            } catch (...) {
                vkDeviceWaitIdle(t.device);
                vkDestroyBuffer(t.device, buffer, nullptr);
                vkFreeMemory(t.device, memory, nullptr);
                throw;
            }
            vkDestroyBuffer(t.device, buffer, nullptr);
            vkFreeMemory(t.device, memory, nullptr);
        } catch (const RenderError& e) {
            failed = true;
            const std::string what = e.what();
            EXPECT_NE(what.find("VK_ERROR_DEVICE_LOST"), std::string::npos) << "submission " << n << ": " << what;
            EXPECT_NE(what.find("device was lost"), std::string::npos) << what;
        }
        ::unsetenv("VKSHADE_FAULT");
        if (!failed) break;
        ++fired;
    }
    EXPECT_GT(fired, 3) << "the sweep should meet every submission of a renderer";
    ::testing::Test::RecordProperty("submissions", fired);
}

TEST_F(Faults, LostDeviceAtEverySubmissionIsReportedAndReleasesEverythingCompute) {
    sweepDeviceLoss(*this, Backend::Compute);
}
TEST_F(Faults, LostDeviceAtEverySubmissionIsReportedAndReleasesEverythingRaster) {
    sweepDeviceLoss(*this, Backend::Raster);
}

TEST(FaultPlan, MalformedValueIsRefused) {
    ::setenv("VKSHADE_FAULT", "alloc:zero", 1);
    RendererOptions o;
    EXPECT_THROW(Renderer r(o), std::invalid_argument);
    ::unsetenv("VKSHADE_FAULT");
}

} // namespace
} // namespace vkshade::test

// The published surface and the engine side: its encoding against the reference and against a plane's
// exact slopes, the GLSL include (glint/water_surface.glsl) run in a compute probe, and a real frame
// loop with two frames in flight that samples the surface in the vertex stage and draws splashes into
// the blend image, with synchronization validation watching.
#include <glint/reference/wave.h>
#include <glint/wave_sim.h>
#include <glint_shaders/test_blend_splat_frag.spv.h>
#include <glint_shaders/test_blend_splat_vert.spv.h>
#include <glint_shaders/test_water_plane_frag.spv.h>
#include <glint_shaders/test_water_plane_vert.spv.h>
#include <glint_shaders/test_water_surface_probe_comp.spv.h>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include <cmath>
#include <cstring>
#include <vector>

#include "context_state.h"
#include "gpu.h"
#include "pipelines.h"
#include "resources.h"
#include "shader_interface.h"
#include "sync.h"
#include "wave_test_support.h"

using namespace glint;

namespace {

bool closeToHalf(float gpu, float exact) {
  return std::abs(gpu - exact) <= 1e-3f * std::abs(exact) + 1e-7f;  // fp16 keeps 11 significant bits
}

}  // namespace

TEST_CASE("the published surface holds height, slopes and velocity as the reference computes them", "[wave][surface]") {
  test::GpuTest gpu;
  // Every edge rule the slopes read beyond an edge: periodic, fixed and absorbing, then fixed on x and
  // reflective and sponge on y.
  const WaveEdges edgeSets[] = {{WaveBoundary::periodic, WaveBoundary::periodic, WaveBoundary::fixed, WaveBoundary::absorbing},
                                {WaveBoundary::fixed, WaveBoundary::fixed, WaveBoundary::reflective, WaveBoundary::sponge}};
  const WaveEdges edges = edgeSets[GENERATE(0, 1)];
  WaveSimDesc desc;
  desc.width = 41;
  desc.height = 29;
  desc.courantSquared = 0.3f;
  desc.edges = edges;
  desc.spongeWidth = 4;
  Result<WaveSim> created = WaveSim::create(test::context(), desc);
  GLINT_REQUIRE_OK(created);
  WaveSim& sim = created.value();
  const WaveSurface handles = sim.surface();
  CHECK(handles.format == VK_FORMAT_R16G16B16A16_SFLOAT);
  CHECK(handles.width == desc.width);
  CHECK(handles.height == desc.height);
  CHECK(handles.state.layout == kSampledByVertexAndFragment.layout);
  CHECK(handles.state.stages == kSampledByVertexAndFragment.stages);

  reference::WaveReference cpu(test::referenceParameters(sim, desc));
  const std::vector<float> h = test::randomField(desc.width, desc.height, 31, 0.8f);
  GLINT_REQUIRE_OK(sim.setState(h));
  cpu.setState(h);
  GLINT_REQUIRE_OK(sim.addDrop({3.0f, 3.0f, 5.0f, -0.4f}));
  cpu.addDrop({3.0f, 3.0f, 5.0f, -0.4f});
  for (int frame = 0; frame < 3; ++frame) {
    GLINT_REQUIRE_OK(test::device().submit([&](VkCommandBuffer cmd) { sim.recordSteps(cmd, 13); }));
    cpu.applyDisturbances();
    cpu.step(13);
  }
  const std::vector<glm::vec4> surface = test::readSurface(sim);
  REQUIRE(surface.size() == size_t(desc.width) * desc.height);
  uint32_t mismatches = 0;
  double largestSlope = 0;
  for (uint32_t y = 0; y < desc.height; ++y) {
    for (uint32_t x = 0; x < desc.width; ++x) {
      const glm::vec4 g = surface[size_t(y) * desc.width + x];
      const reference::PublishedTexel c = cpu.published(x, y);
      largestSlope = std::max(largestSlope, double(std::abs(c.slopeX)));
      if (!closeToHalf(g.x, c.height) || !closeToHalf(g.y, c.slopeX) || !closeToHalf(g.z, c.slopeY) ||
          !closeToHalf(g.w, c.velocity)) {
        if (++mismatches < 5)
          FAIL_CHECK("cell " << x << ", " << y << ": GPU (" << g.x << ", " << g.y << ", " << g.z << ", " << g.w
                             << ") reference (" << c.height << ", " << c.slopeX << ", " << c.slopeY << ", "
                             << c.velocity << ")");
      }
    }
  }
  CHECK(mismatches == 0);
  CHECK(largestSlope > 0.01);
  // The same handles, frame after frame.
  CHECK(sim.surface().image == handles.image);
  CHECK(sim.surface().view == handles.view);
  CHECK(sim.surface().sampler == handles.sampler);
}

namespace {

// Runs test_water_surface_probe.comp: glintWaterSurface() at every texel centre, read back.
struct SurfaceProbe {
  std::vector<glm::vec4> results;  // per cell: (position, velocity), (normal, 0)
};

SurfaceProbe probe(WaveSim& sim, float worldX, float worldZ, float heightScale, uint32_t steps) {
  const detail::ContextState& c = test::context().state();
  const WaveSurface& surface = sim.surface();
  const VkDescriptorSetLayoutBinding bindings[] = {
      detail::computeBinding(0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER),
      detail::computeBinding(1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER)};
  detail::ComputePipelineDesc pipelineDesc;
  pipelineDesc.name = "water surface probe";
  pipelineDesc.spirv = spirv::test_water_surface_probe_comp;
  pipelineDesc.bindings = bindings;
  pipelineDesc.pushConstantSize = sizeof(gpu::WaveSurfaceProbeConstants);
  Result<detail::ComputePipeline> pipeline = detail::createComputePipeline(c, pipelineDesc);
  REQUIRE(pipeline.ok());
  const size_t cells = size_t(surface.width) * surface.height;
  Result<detail::GpuBuffer> buffer = detail::createBuffer(c, cells * 2 * sizeof(glm::vec4), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                                                          detail::MemoryUse::hostVisible, "probe results");
  REQUIRE(buffer.ok());
  Result<VkDescriptorPool> pool = detail::createDescriptorPool(c, bindings, 1, "probe");
  REQUIRE(pool.ok());
  Result<VkDescriptorSet> set = detail::allocateDescriptorSet(c, pool.value(), pipeline->setLayout, "probe");
  REQUIRE(set.ok());
  detail::DescriptorWriter(set.value())
      .sampledImage(0, surface.view, surface.sampler, surface.state.layout)
      .storageBuffer(1, buffer->buffer)
      .update(c);
  GLINT_REQUIRE_OK(test::device().submit([&](VkCommandBuffer cmd) {
    sim.recordSteps(cmd, steps);  // leaves the surface in kSampledByCompute, as this sim was told
    detail::bindCompute(c, cmd, pipeline.value(), set.value());
    const gpu::WaveSurfaceProbeConstants constants{surface.width, surface.height, worldX, worldZ, heightScale};
    detail::pushConstants(c, cmd, pipeline.value(), constants);
    c.vk.vkCmdDispatch(cmd, detail::divideRoundingUp(surface.width, 8), detail::divideRoundingUp(surface.height, 8), 1);
    const VkMemoryBarrier2 toHost = detail::memoryBarrier(VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                                                          VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                                                          VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT);
    detail::pipelineBarrier(c.vk, cmd, {}, std::span(&toHost, 1));
  }));
  SurfaceProbe out;
  out.results.resize(cells * 2);
  std::memcpy(out.results.data(), buffer->mapped, cells * 2 * sizeof(glm::vec4));
  c.vk.vkDestroyDescriptorPool(c.device, pool.value(), c.allocator);
  detail::destroy(c, buffer.value());
  detail::destroy(c, pipeline.value());
  return out;
}

}  // namespace

TEST_CASE("glint/water_surface.glsl displaces by the height and tilts by the slopes, at texel centres",
          "[wave][surface]") {
  test::GpuTest gpu;
  WaveSimDesc desc;
  desc.width = 24;
  desc.height = 18;
  desc.courantSquared = 0.25f;
  desc.publishedState = kSampledByCompute;
  Result<WaveSim> created = WaveSim::create(test::context(), desc);
  GLINT_REQUIRE_OK(created);
  WaveSim& sim = created.value();
  const float worldX = 12.0f, worldZ = 4.5f, heightScale = 2.0f;  // cells of 0.5 x 0.25 local units

  // A tilted plane h = a x + b y: interior slopes are exactly a and b per cell, whatever the code says.
  const float a = 0.01f, b = -0.02f;
  std::vector<float> plane(desc.width * desc.height);
  for (uint32_t y = 0; y < desc.height; ++y)
    for (uint32_t x = 0; x < desc.width; ++x) plane[y * desc.width + x] = a * float(x) + b * float(y) + 1.0f;
  GLINT_REQUIRE_OK(sim.setState(plane));
  SurfaceProbe planeProbe = probe(sim, worldX, worldZ, heightScale, 0);
  const glm::vec3 planeNormal =
      glm::normalize(glm::vec3(-heightScale * a / (worldX / desc.width), 1.0f, -heightScale * b / (worldZ / desc.height)));
  for (uint32_t y = 1; y + 1 < desc.height; ++y) {
    for (uint32_t x = 1; x + 1 < desc.width; ++x) {
      const size_t i = size_t(y) * desc.width + x;
      const glm::vec3 position(planeProbe.results[2 * i]);
      const glm::vec3 normal(planeProbe.results[2 * i + 1]);
      INFO("cell " << x << ", " << y);
      REQUIRE(position.x == Approx((x + 0.5) / desc.width * worldX).epsilon(1e-6));
      REQUIRE(position.z == Approx((y + 0.5) / desc.height * worldZ).epsilon(1e-6));
      REQUIRE(position.y == Approx(heightScale * plane[i]).epsilon(1e-3));  // fp16
      REQUIRE(glm::length(normal - planeNormal) < 2e-3f);
    }
  }

  // Moving water: the include must agree with the texels it samples (read back separately).
  GLINT_REQUIRE_OK(sim.setState(test::randomField(desc.width, desc.height, 41, 0.3f)));
  GLINT_REQUIRE_OK(sim.addDrop({12.0f, 9.0f, 4.0f, 0.2f}));
  SurfaceProbe waterProbe = probe(sim, worldX, worldZ, heightScale, 7);
  const std::vector<glm::vec4> texels = test::readSurface(sim);
  double worstPosition = 0, worstNormal = 0;
  for (size_t i = 0; i < texels.size(); ++i) {
    const glm::vec4 t = texels[i];
    const glm::vec3 expectedNormal = glm::normalize(
        glm::vec3(-heightScale * t.y / (worldX / desc.width), 1.0f, -heightScale * t.z / (worldZ / desc.height)));
    worstPosition = std::max(worstPosition, double(std::abs(waterProbe.results[2 * i].y - heightScale * t.x)));
    worstNormal = std::max(worstNormal, double(glm::length(glm::vec3(waterProbe.results[2 * i + 1]) - expectedNormal)));
    CHECK(waterProbe.results[2 * i].w == t.w);
  }
  CHECK(worstPosition < 1e-6);
  CHECK(worstNormal < 1e-5);
}

// ---- a frame loop of an engine ----------------------------------------------------------------------

namespace {

#define GLINT_TEST_FRAME_FUNCTIONS(X) \
  X(vkCreateCommandPool)              \
  X(vkDestroyCommandPool)             \
  X(vkAllocateCommandBuffers)         \
  X(vkBeginCommandBuffer)             \
  X(vkEndCommandBuffer)               \
  X(vkResetCommandBuffer)             \
  X(vkQueueSubmit2)                   \
  X(vkQueueWaitIdle)                  \
  X(vkCreateFence)                    \
  X(vkDestroyFence)                   \
  X(vkWaitForFences)                  \
  X(vkResetFences)

struct FrameFunctions {
#define GLINT_DECLARE(name) PFN_##name name = nullptr;
  GLINT_TEST_FRAME_FUNCTIONS(GLINT_DECLARE)
#undef GLINT_DECLARE
  explicit FrameFunctions(HeadlessDevice& device) {
#define GLINT_LOAD(name) name = reinterpret_cast<PFN_##name>(device.getDeviceProcAddr()(device.device(), #name));
    GLINT_TEST_FRAME_FUNCTIONS(GLINT_LOAD)
#undef GLINT_LOAD
  }
};

struct GraphicsPipeline {
  VkDescriptorSetLayout setLayout = VK_NULL_HANDLE;
  VkPipelineLayout layout = VK_NULL_HANDLE;
  VkPipeline pipeline = VK_NULL_HANDLE;
};

struct PipelineSpec {
  std::span<const uint32_t> vertex, fragment;
  VkPrimitiveTopology topology;
  VkFormat colorFormat;
  bool additive;
  bool sampledSurface;  // binding 0: the surface, in the vertex stage
  uint32_t pushSize;
};

GraphicsPipeline createGraphicsPipeline(const detail::ContextState& c, const PipelineSpec& spec) {
  GraphicsPipeline out;
  VkDescriptorSetLayoutBinding binding{0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, VK_SHADER_STAGE_VERTEX_BIT, nullptr};
  VkDescriptorSetLayoutCreateInfo setInfo{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  setInfo.bindingCount = spec.sampledSurface ? 1 : 0;
  setInfo.pBindings = &binding;
  REQUIRE(c.vk.vkCreateDescriptorSetLayout(c.device, &setInfo, c.allocator, &out.setLayout) == VK_SUCCESS);
  VkPushConstantRange range{VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, spec.pushSize};
  VkPipelineLayoutCreateInfo layoutInfo{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  layoutInfo.setLayoutCount = 1;
  layoutInfo.pSetLayouts = &out.setLayout;
  layoutInfo.pushConstantRangeCount = spec.pushSize > 0 ? 1 : 0;
  layoutInfo.pPushConstantRanges = &range;
  REQUIRE(c.vk.vkCreatePipelineLayout(c.device, &layoutInfo, c.allocator, &out.layout) == VK_SUCCESS);

  VkShaderModule modules[2] = {};
  const std::span<const uint32_t> code[2] = {spec.vertex, spec.fragment};
  VkPipelineShaderStageCreateInfo stages[2] = {};
  for (int i = 0; i < 2; ++i) {
    VkShaderModuleCreateInfo moduleInfo{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    moduleInfo.codeSize = code[i].size_bytes();
    moduleInfo.pCode = code[i].data();
    REQUIRE(c.vk.vkCreateShaderModule(c.device, &moduleInfo, c.allocator, &modules[i]) == VK_SUCCESS);
    stages[i] = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
    stages[i].stage = i == 0 ? VK_SHADER_STAGE_VERTEX_BIT : VK_SHADER_STAGE_FRAGMENT_BIT;
    stages[i].module = modules[i];
    stages[i].pName = "main";
  }
  VkPipelineRenderingCreateInfo rendering{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
  rendering.colorAttachmentCount = 1;
  rendering.pColorAttachmentFormats = &spec.colorFormat;
  VkPipelineVertexInputStateCreateInfo vertexInput{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
  VkPipelineInputAssemblyStateCreateInfo assembly{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
  assembly.topology = spec.topology;
  VkPipelineViewportStateCreateInfo viewport{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
  viewport.viewportCount = 1;
  viewport.scissorCount = 1;
  VkPipelineRasterizationStateCreateInfo raster{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
  raster.polygonMode = VK_POLYGON_MODE_FILL;
  raster.cullMode = VK_CULL_MODE_NONE;
  raster.lineWidth = 1.0f;
  VkPipelineMultisampleStateCreateInfo multisample{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
  multisample.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
  VkPipelineColorBlendAttachmentState attachment{};
  attachment.colorWriteMask = VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT | VK_COLOR_COMPONENT_B_BIT |
                              VK_COLOR_COMPONENT_A_BIT;
  if (spec.additive) {
    attachment.blendEnable = VK_TRUE;
    attachment.srcColorBlendFactor = attachment.dstColorBlendFactor = VK_BLEND_FACTOR_ONE;
    attachment.srcAlphaBlendFactor = attachment.dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
    attachment.colorBlendOp = attachment.alphaBlendOp = VK_BLEND_OP_ADD;
  }
  VkPipelineColorBlendStateCreateInfo blend{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
  blend.attachmentCount = 1;
  blend.pAttachments = &attachment;
  const VkDynamicState dynamics[] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
  VkPipelineDynamicStateCreateInfo dynamic{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
  dynamic.dynamicStateCount = 2;
  dynamic.pDynamicStates = dynamics;
  VkGraphicsPipelineCreateInfo info{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
  info.pNext = &rendering;
  info.stageCount = 2;
  info.pStages = stages;
  info.pVertexInputState = &vertexInput;
  info.pInputAssemblyState = &assembly;
  info.pViewportState = &viewport;
  info.pRasterizationState = &raster;
  info.pMultisampleState = &multisample;
  info.pColorBlendState = &blend;
  info.pDynamicState = &dynamic;
  info.layout = out.layout;
  REQUIRE(c.vk.vkCreateGraphicsPipelines(c.device, VK_NULL_HANDLE, 1, &info, c.allocator, &out.pipeline) == VK_SUCCESS);
  for (VkShaderModule module : modules) c.vk.vkDestroyShaderModule(c.device, module, c.allocator);
  return out;
}

void destroy(const detail::ContextState& c, GraphicsPipeline& p) {
  c.vk.vkDestroyPipeline(c.device, p.pipeline, c.allocator);
  c.vk.vkDestroyPipelineLayout(c.device, p.layout, c.allocator);
  c.vk.vkDestroyDescriptorSetLayout(c.device, p.setLayout, c.allocator);
}

void beginRendering(const detail::ContextState& c, VkCommandBuffer cmd, VkImageView view, uint32_t width,
                    uint32_t height, VkAttachmentLoadOp load) {
  VkRenderingAttachmentInfo color{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  color.imageView = view;
  color.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  color.loadOp = load;
  color.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  VkRenderingInfo info{VK_STRUCTURE_TYPE_RENDERING_INFO};
  info.renderArea = {{0, 0}, {width, height}};
  info.layerCount = 1;
  info.colorAttachmentCount = 1;
  info.pColorAttachments = &color;
  c.vk.vkCmdBeginRendering(cmd, &info);
  const VkViewport viewport{0, 0, float(width), float(height), 0, 1};
  const VkRect2D scissor{{0, 0}, {width, height}};
  c.vk.vkCmdSetViewport(cmd, 0, 1, &viewport);
  c.vk.vkCmdSetScissor(cmd, 0, 1, &scissor);
}

struct SplatConstants {
  float rect[4];
  float amount[4];
};

}  // namespace

namespace {

// Two command buffers in flight, each holding `recordsPerCommandBuffer` whole frames (record, draw the
// water, splash), so with 2 the engine-side reads and the next record() meet inside one command
// buffer, where synchronization validation sees every hazard between them (across submissions the
// layer checks less).
void frameLoop(uint32_t recordsPerCommandBuffer) {
  test::GpuTest gpu;
  HeadlessDevice& device = test::device();
  const detail::ContextState& c = test::context().state();
  const FrameFunctions fn(device);

  WaveSimDesc desc;
  desc.width = 64;
  desc.height = 48;
  desc.cellSize = 0.1f;
  desc.waveSpeed = 2.5f;  // k = (2.5 / (60 * 0.1))^2 = 0.174
  desc.dampingPerSecond = 0.2f;
  desc.stepRate = 60.0f;
  desc.edges = {WaveBoundary::absorbing, WaveBoundary::sponge, WaveBoundary::reflective, WaveBoundary::fixed};
  desc.spongeWidth = 8;
  desc.blendFormat = VK_FORMAT_R16_SFLOAT;
  desc.framesInFlight = 2 * recordsPerCommandBuffer;
  Result<WaveSim> created = WaveSim::create(test::context(), desc);
  GLINT_REQUIRE_OK(created);
  WaveSim& sim = created.value();
  reference::WaveReference cpu(test::referenceParameters(sim, desc));

  // The engine's side: a point per cell displaced in the vertex stage, and a splash pipeline.
  const VkFormat targetFormat = VK_FORMAT_R8G8B8A8_UNORM;
  GraphicsPipeline water = createGraphicsPipeline(
      c, {spirv::test_water_plane_vert, spirv::test_water_plane_frag, VK_PRIMITIVE_TOPOLOGY_POINT_LIST, targetFormat,
          false, true, 0});
  GraphicsPipeline splat = createGraphicsPipeline(
      c, {spirv::test_blend_splat_vert, spirv::test_blend_splat_frag, VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST,
          desc.blendFormat, true, false, sizeof(SplatConstants)});
  detail::ImageDesc targetDesc;
  targetDesc.format = targetFormat;
  targetDesc.width = 64;
  targetDesc.height = 64;
  targetDesc.usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT;
  targetDesc.name = "water target";
  Result<detail::GpuImage> target = detail::createImage(c, targetDesc);
  GLINT_REQUIRE_OK(target);
  VkDescriptorPoolSize poolSize{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1};
  VkDescriptorPoolCreateInfo poolInfo{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  poolInfo.maxSets = 1;
  poolInfo.poolSizeCount = 1;
  poolInfo.pPoolSizes = &poolSize;
  VkDescriptorPool pool = VK_NULL_HANDLE;
  REQUIRE(c.vk.vkCreateDescriptorPool(c.device, &poolInfo, c.allocator, &pool) == VK_SUCCESS);
  Result<VkDescriptorSet> set = detail::allocateDescriptorSet(c, pool, water.setLayout, "water");
  GLINT_REQUIRE_OK(set);
  // Bound once: the surface's handles never change.
  detail::DescriptorWriter(set.value())
      .sampledImage(0, sim.surface().view, sim.surface().sampler, sim.surface().state.layout)
      .update(c);

  VkCommandPoolCreateInfo commandPoolInfo{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  commandPoolInfo.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
  commandPoolInfo.queueFamilyIndex = device.queueFamilyIndex();
  VkCommandPool commandPool = VK_NULL_HANDLE;
  REQUIRE(fn.vkCreateCommandPool(c.device, &commandPoolInfo, c.allocator, &commandPool) == VK_SUCCESS);
  VkCommandBuffer commands[2] = {};
  VkCommandBufferAllocateInfo allocateInfo{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  allocateInfo.commandPool = commandPool;
  allocateInfo.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  allocateInfo.commandBufferCount = 2;
  REQUIRE(fn.vkAllocateCommandBuffers(c.device, &allocateInfo, commands) == VK_SUCCESS);
  VkFence fences[2] = {};
  for (VkFence& fence : fences) {
    VkFenceCreateInfo fenceInfo{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    fenceInfo.flags = VK_FENCE_CREATE_SIGNALED_BIT;
    REQUIRE(fn.vkCreateFence(c.device, &fenceInfo, c.allocator, &fence) == VK_SUCCESS);
  }

  // The splash covers cells x in [10, 20), y in [5, 15) (its edges lie on texel boundaries) with 1/128,
  // exact in fp16 whatever rounding the blend unit does.
  const float amount = 1.0f / 128.0f;
  const SplatConstants splash{{2.0f * 10 / 64 - 1, 2.0f * 5 / 48 - 1, 2.0f * 20 / 64 - 1, 2.0f * 15 / 48 - 1},
                              {amount, 0, 0, 0}};
  std::vector<float> splashCells(size_t(desc.width) * desc.height, 0.0f);
  for (uint32_t y = 5; y < 15; ++y)
    for (uint32_t x = 10; x < 20; ++x) splashCells[y * desc.width + x] = amount;

  const int frames = 60;
  uint32_t totalSteps = 0;
  for (int frame = 0; frame < frames; ++frame) {
    const uint32_t f = uint32_t(frame) / recordsPerCommandBuffer % 2;
    const bool firstOfCommandBuffer = frame % recordsPerCommandBuffer == 0;
    const bool lastOfCommandBuffer = (frame + 1) % recordsPerCommandBuffer == 0;
    VkCommandBuffer cmd = commands[f];
    if (firstOfCommandBuffer) {
      REQUIRE(fn.vkWaitForFences(c.device, 1, &fences[f], VK_TRUE, UINT64_MAX) == VK_SUCCESS);
      REQUIRE(fn.vkResetFences(c.device, 1, &fences[f]) == VK_SUCCESS);
      REQUIRE(fn.vkResetCommandBuffer(cmd, 0) == VK_SUCCESS);
      VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
      begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
      REQUIRE(fn.vkBeginCommandBuffer(cmd, &begin) == VK_SUCCESS);
    }

    // Game logic: drops now and then, a boat on a circle.
    if (frame % 9 == 0) {
      const WaveDrop drop{8.0f + float(frame % 40), 10.0f + float(frame % 25), 3.0f, -0.2f};
      GLINT_REQUIRE_OK(sim.addDrop(drop));
      cpu.addDrop(drop);
    }
    const float angle = 0.08f * float(frame);
    const WaveBody boat{32.0f + 12.0f * std::cos(angle), 24.0f + 10.0f * std::sin(angle), angle + 1.5707963f, 4.0f,
                        1.5f, 0.1f};
    GLINT_REQUIRE_OK(sim.setBody(0, boat));
    cpu.setBody(0, boat);

    const uint32_t steps = sim.record(cmd, 1.0 / 60.0);
    totalSteps += steps;
    cpu.applyDisturbances();
    cpu.step(steps);

    // Draw the water: the vertex stage samples the surface record() just published.
    const ImageState colorWrite{VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                                VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT};
    const ImageState lastFrame{VK_IMAGE_LAYOUT_UNDEFINED, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                               VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT};
    detail::pipelineBarrier(c.vk, cmd, {detail::imageBarrier(target->image, lastFrame, colorWrite)});
    beginRendering(c, cmd, target->view, 64, 64, VK_ATTACHMENT_LOAD_OP_CLEAR);
    c.vk.vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, water.pipeline);
    c.vk.vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, water.layout, 0, 1, &set.value(), 0, nullptr);
    c.vk.vkCmdDraw(cmd, desc.width * desc.height, 1, 0, 0);
    c.vk.vkCmdEndRendering(cmd);

    // A splash into the blend image, left by record() ready for additive blending; the next record adds it.
    const WaveBlendTarget blendTarget = sim.blendTarget();
    beginRendering(c, cmd, blendTarget.view, blendTarget.width, blendTarget.height, VK_ATTACHMENT_LOAD_OP_LOAD);
    c.vk.vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, splat.pipeline);
    c.vk.vkCmdPushConstants(cmd, splat.layout, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                            sizeof splash, &splash);
    c.vk.vkCmdDraw(cmd, 6, 1, 0, 0);
    c.vk.vkCmdEndRendering(cmd);
    cpu.addDisplacement(splashCells);

    CHECK(sim.nonFiniteCells() == 0);  // read every frame without a stall
    if (!lastOfCommandBuffer) continue;
    REQUIRE(fn.vkEndCommandBuffer(cmd) == VK_SUCCESS);
    VkCommandBufferSubmitInfo commandInfo{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
    commandInfo.commandBuffer = cmd;
    VkSubmitInfo2 submit{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
    submit.commandBufferInfoCount = 1;
    submit.pCommandBufferInfos = &commandInfo;
    REQUIRE(fn.vkQueueSubmit2(device.queue(), 1, &submit, fences[f]) == VK_SUCCESS);
  }
  REQUIRE(fn.vkQueueWaitIdle(device.queue()) == VK_SUCCESS);
  CHECK(totalSteps == uint32_t(frames));

  const test::HeightField state = test::readState(sim);
  const double difference = test::maxAbsDifference(state.current, cpu.heights());
  std::printf("frame loop, %d frames, %u per command buffer, %u in flight: GPU vs CPU max |diff| %.3g, max |h| %.3g\n",
              frames, recordsPerCommandBuffer, desc.framesInFlight, difference, test::maxAbs(cpu.heights()));
  CHECK(difference <= 1e-5 * std::max(0.2, test::maxAbs(cpu.heights())));
  CHECK(test::maxAbs(cpu.heights()) > 0.01);
  CHECK(sim.nonFiniteCellsWhenIdle() == 0);

  for (VkFence fence : fences) fn.vkDestroyFence(c.device, fence, c.allocator);
  fn.vkDestroyCommandPool(c.device, commandPool, c.allocator);
  c.vk.vkDestroyDescriptorPool(c.device, pool, c.allocator);
  detail::destroy(c, target.value());
  destroy(c, water);
  destroy(c, splat);
}

}  // namespace

TEST_CASE("a frame loop with two frames in flight samples the surface in the vertex stage and splashes into the "
          "blend image, with synchronization validation silent",
          "[wave][surface][frames]") {
  frameLoop(1);
  frameLoop(2);
}

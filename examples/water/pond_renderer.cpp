#include "pond_renderer.h"

#include <glint/grid_mesh.h>

#include <glint_shaders/boat_frag.spv.h>
#include <glint_shaders/boat_vert.spv.h>
#include <glint_shaders/caustics_frag.spv.h>
#include <glint_shaders/caustics_vert.spv.h>
#include <glint_shaders/sky_frag.spv.h>
#include <glint_shaders/sky_vert.spv.h>
#include <glint_shaders/terrain_frag.spv.h>
#include <glint_shaders/terrain_vert.spv.h>
#include <glint_shaders/water_frag.spv.h>
#include <glint_shaders/water_normals_frag.spv.h>
#include <glint_shaders/water_vert.spv.h>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/packing.hpp>

#include <cstring>

#include "shaders/pond_interface.h"

namespace pond {

namespace {

constexpr VkFormat kDepthFormat = VK_FORMAT_D32_SFLOAT;
constexpr VkFormat kLightFormat = VK_FORMAT_R16_SFLOAT;
constexpr VkFormat kNormalFormat = VK_FORMAT_R16G16B16A16_SFLOAT;

// The water normal map between frames: last read by the mip generator's compute sampling.
constexpr glint::ImageState kNormalsRead{VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                                         VK_ACCESS_2_SHADER_SAMPLED_READ_BIT};
constexpr glint::ImageState kNormalsWritten{VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                                            VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                                            VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT};

template <class T>
std::span<const std::byte> bytesOf(const std::vector<T>& values) {
  return std::as_bytes(std::span(values));
}

glint::GridMesh gridOrDie(uint32_t size) {
  glint::Result<glint::GridMesh> mesh = glint::buildGridMesh(size, size);
  if (!mesh) throw std::runtime_error(mesh.message());
  return std::move(mesh).value();
}

}  // namespace

PondRenderer::PondRenderer(glint::HeadlessDevice& uploader, const PondRendererDesc& desc)
    : desc_(desc), device_(uploader.device()), objects_(uploader.physicalDevice(), uploader.device()) {
  // Meshes: the water and terrain planes are glint grid meshes (uv only); the boat a small hull.
  const glint::GridMesh water = gridOrDie(desc.waterGridSize);
  const glint::GridMesh terrain = gridOrDie(desc.terrainSize);
  waterGrid_ = objects_.createBuffer(water.uvs.size() * sizeof(float), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT, bytesOf(water.uvs));
  waterIndices_ = objects_.createBuffer(water.indices.size() * 4, VK_BUFFER_USAGE_INDEX_BUFFER_BIT, bytesOf(water.indices));
  waterIndexCount_ = uint32_t(water.indices.size());
  terrainGrid_ =
      objects_.createBuffer(terrain.uvs.size() * sizeof(float), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT, bytesOf(terrain.uvs));
  terrainIndices_ =
      objects_.createBuffer(terrain.indices.size() * 4, VK_BUFFER_USAGE_INDEX_BUFFER_BIT, bytesOf(terrain.indices));
  terrainIndexCount_ = uint32_t(terrain.indices.size());
  const std::vector<float> hull = boatHullVertices();
  boatVertices_ = objects_.createBuffer(hull.size() * sizeof(float), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT, bytesOf(hull));
  boatVertexCount_ = uint32_t(hull.size() / 6);

  // The terrain (height, rock), once, as RG16F (linear filtering of it is guaranteed).
  terrain_ = objects_.createImage(VK_FORMAT_R16G16_SFLOAT, {desc.terrainSize, desc.terrainSize},
                                  VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT);
  std::vector<uint16_t> heights;
  for (float h : sampleTerrain(desc.terrainSize)) heights.push_back(glm::packHalf1x16(h));
  glint::ImageRegion region;
  region.image = terrain_.image;
  region.format = VK_FORMAT_R16G16_SFLOAT;
  region.width = region.height = desc.terrainSize;
  glint::Status uploaded = uploader.writeImage(region, bytesOf(heights), glint::kSampledByVertexAndFragment);
  if (!uploaded) throw std::runtime_error(uploaded.message());

  caustics_ = objects_.createImage(kLightFormat, {desc.causticsSize, desc.causticsSize},
                                   VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT);
  depth_ = objects_.createImage(kDepthFormat, desc.extent, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT,
                                VK_IMAGE_ASPECT_DEPTH_BIT);
  for (uint32_t i = 0; i < desc.framesInFlight; ++i)
    uniforms_.push_back(objects_.createBuffer(sizeof(gpu::PondUniforms), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT));

  // The water's normal map, one texel per cell, and glint's Toksvig mip chain of it.
  waterNormals_ = objects_.createImage(kNormalFormat, {desc.waterGridSize, desc.waterGridSize},
                                       VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT);
  glint::ToksvigMipGeneratorDesc mips;
  mips.width = mips.height = desc.waterGridSize;
  mips.decoding.encoding = glint::NormalEncoding::rgba16Float;
  mips.source = glint::MipSource::engineImage;
  mips.sourceImage = {waterNormals_.image, kNormalFormat, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT,
                      desc.waterGridSize, desc.waterGridSize, 0, 0};
  glint::Result<glint::ToksvigMipGenerator> generator = glint::ToksvigMipGenerator::create(uploader.context(), mips);
  if (!generator) throw std::runtime_error(generator.message());
  normalMips_.emplace(std::move(generator).value());

  VkSamplerCreateInfo sampler{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
  sampler.magFilter = sampler.minFilter = VK_FILTER_LINEAR;
  sampler.addressModeU = sampler.addressModeV = sampler.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
  check(vkCreateSampler(device_, &sampler, nullptr, &linearClamp_), "vkCreateSampler");
  sampler.mipmapMode = VK_SAMPLER_MIPMAP_MODE_LINEAR;
  sampler.maxLod = VK_LOD_CLAMP_NONE;
  check(vkCreateSampler(device_, &sampler, nullptr, &trilinear_), "vkCreateSampler");

  const VkShaderStageFlags both = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;
  const VkDescriptorSetLayoutBinding bindings[] = {
      {0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1, both, nullptr},
      {1, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, both, nullptr},
      {2, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, both, nullptr},
      {3, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, both, nullptr},
      {4, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, both, nullptr},
  };
  constexpr uint32_t kBindings = 5;
  VkDescriptorSetLayoutCreateInfo setInfo{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  setInfo.bindingCount = kBindings;
  setInfo.pBindings = bindings;
  check(vkCreateDescriptorSetLayout(device_, &setInfo, nullptr, &setLayout_), "vkCreateDescriptorSetLayout");
  VkPipelineLayoutCreateInfo layoutInfo{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  layoutInfo.setLayoutCount = 1;
  layoutInfo.pSetLayouts = &setLayout_;
  check(vkCreatePipelineLayout(device_, &layoutInfo, nullptr, &layout_), "vkCreatePipelineLayout");

  const VkDescriptorPoolSize sizes[] = {{VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, desc.framesInFlight},
                                        {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, (kBindings - 1) * desc.framesInFlight}};
  VkDescriptorPoolCreateInfo poolInfo{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  poolInfo.maxSets = desc.framesInFlight;
  poolInfo.poolSizeCount = 2;
  poolInfo.pPoolSizes = sizes;
  check(vkCreateDescriptorPool(device_, &poolInfo, nullptr, &pool_), "vkCreateDescriptorPool");
  for (uint32_t i = 0; i < desc.framesInFlight; ++i) {
    VkDescriptorSetAllocateInfo allocate{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    allocate.descriptorPool = pool_;
    allocate.descriptorSetCount = 1;
    allocate.pSetLayouts = &setLayout_;
    VkDescriptorSet set = VK_NULL_HANDLE;
    check(vkAllocateDescriptorSets(device_, &allocate, &set), "vkAllocateDescriptorSets");
    const VkDescriptorBufferInfo uniform{uniforms_[i].buffer, 0, VK_WHOLE_SIZE};
    const VkDescriptorImageInfo images[] = {
        {desc.surfaceSampler, desc.surfaceView, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL},
        {linearClamp_, terrain_.view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL},
        {linearClamp_, caustics_.view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL},
        {trilinear_, normalMips_->normalMips().view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL},
    };
    VkWriteDescriptorSet writes[kBindings]{};
    for (uint32_t b = 0; b < kBindings; ++b) {
      writes[b] = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
      writes[b].dstSet = set;
      writes[b].dstBinding = b;
      writes[b].descriptorCount = 1;
      writes[b].descriptorType = bindings[b].descriptorType;
      if (b == 0) writes[b].pBufferInfo = &uniform;
      else writes[b].pImageInfo = &images[b - 1];
    }
    vkUpdateDescriptorSets(device_, kBindings, writes, 0, nullptr);
    sets_.push_back(set);
  }
  createPipelines();
}

PondRenderer::~PondRenderer() {
  for (VkPipeline pipeline : {causticsPipeline_, sky_, terrainPipeline_, boat_, water_, normalsPipeline_})
    vkDestroyPipeline(device_, pipeline, nullptr);
  normalMips_.reset();
  vkDestroySampler(device_, trilinear_, nullptr);
  vkDestroyDescriptorPool(device_, pool_, nullptr);
  vkDestroyPipelineLayout(device_, layout_, nullptr);
  vkDestroyDescriptorSetLayout(device_, setLayout_, nullptr);
  vkDestroySampler(device_, linearClamp_, nullptr);
  for (GpuBuffer& buffer : uniforms_) objects_.destroy(buffer);
  for (GpuBuffer* buffer : {&waterGrid_, &waterIndices_, &terrainGrid_, &terrainIndices_, &boatVertices_})
    objects_.destroy(*buffer);
  for (GpuImage* image : {&terrain_, &caustics_, &depth_, &waterNormals_}) objects_.destroy(*image);
}

VkPipeline PondRenderer::createPipeline(std::span<const uint32_t> vertex, std::span<const uint32_t> fragment,
                                        VkFormat colorFormat, DepthUse depth, bool additive, uint32_t vertexStride,
                                        std::span<const VkVertexInputAttributeDescription> attributes) {
  VkShaderModule modules[2] = {objects_.createShader(vertex), objects_.createShader(fragment)};
  VkPipelineShaderStageCreateInfo stages[2]{};
  for (int i = 0; i < 2; ++i) {
    stages[i] = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
    stages[i].stage = i == 0 ? VK_SHADER_STAGE_VERTEX_BIT : VK_SHADER_STAGE_FRAGMENT_BIT;
    stages[i].module = modules[i];
    stages[i].pName = "main";
  }
  const VkVertexInputBindingDescription binding{0, vertexStride, VK_VERTEX_INPUT_RATE_VERTEX};
  VkPipelineVertexInputStateCreateInfo input{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
  input.vertexBindingDescriptionCount = vertexStride > 0 ? 1 : 0;
  input.pVertexBindingDescriptions = &binding;
  input.vertexAttributeDescriptionCount = uint32_t(attributes.size());
  input.pVertexAttributeDescriptions = attributes.data();
  VkPipelineInputAssemblyStateCreateInfo assembly{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
  assembly.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
  VkPipelineViewportStateCreateInfo viewport{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
  viewport.viewportCount = 1;
  viewport.scissorCount = 1;
  VkPipelineRasterizationStateCreateInfo raster{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
  raster.polygonMode = VK_POLYGON_MODE_FILL;
  raster.cullMode = VK_CULL_MODE_NONE;
  raster.lineWidth = 1.0f;
  VkPipelineMultisampleStateCreateInfo multisample{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
  multisample.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
  VkPipelineDepthStencilStateCreateInfo depthState{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
  depthState.depthTestEnable = depth == DepthUse::testAndWrite;
  depthState.depthWriteEnable = depth == DepthUse::testAndWrite;
  depthState.depthCompareOp = VK_COMPARE_OP_LESS_OR_EQUAL;
  VkPipelineColorBlendAttachmentState blend{};
  blend.colorWriteMask = VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT | VK_COLOR_COMPONENT_B_BIT |
                         VK_COLOR_COMPONENT_A_BIT;
  if (additive) {
    blend.blendEnable = VK_TRUE;
    blend.srcColorBlendFactor = blend.dstColorBlendFactor = VK_BLEND_FACTOR_ONE;
    blend.srcAlphaBlendFactor = blend.dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
    blend.colorBlendOp = blend.alphaBlendOp = VK_BLEND_OP_ADD;
  }
  VkPipelineColorBlendStateCreateInfo blendState{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
  blendState.attachmentCount = 1;
  blendState.pAttachments = &blend;
  const VkDynamicState dynamic[] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
  VkPipelineDynamicStateCreateInfo dynamicState{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
  dynamicState.dynamicStateCount = 2;
  dynamicState.pDynamicStates = dynamic;
  VkPipelineRenderingCreateInfo rendering{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
  rendering.colorAttachmentCount = 1;
  rendering.pColorAttachmentFormats = &colorFormat;
  rendering.depthAttachmentFormat = depth == DepthUse::none ? VK_FORMAT_UNDEFINED : kDepthFormat;

  VkGraphicsPipelineCreateInfo info{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO, &rendering};
  info.stageCount = 2;
  info.pStages = stages;
  info.pVertexInputState = &input;
  info.pInputAssemblyState = &assembly;
  info.pViewportState = &viewport;
  info.pRasterizationState = &raster;
  info.pMultisampleState = &multisample;
  info.pDepthStencilState = &depthState;
  info.pColorBlendState = &blendState;
  info.pDynamicState = &dynamicState;
  info.layout = layout_;
  VkPipeline pipeline = VK_NULL_HANDLE;
  check(vkCreateGraphicsPipelines(device_, VK_NULL_HANDLE, 1, &info, nullptr, &pipeline), "vkCreateGraphicsPipelines");
  for (VkShaderModule module : modules) vkDestroyShaderModule(device_, module, nullptr);
  return pipeline;
}

void PondRenderer::createPipelines() {
  using namespace glint::spirv;
  const VkVertexInputAttributeDescription uv[] = {{0, 0, VK_FORMAT_R32G32_SFLOAT, 0}};
  const VkVertexInputAttributeDescription hull[] = {{0, 0, VK_FORMAT_R32G32B32_SFLOAT, 0},
                                                    {1, 0, VK_FORMAT_R32G32B32_SFLOAT, 12}};
  causticsPipeline_ = createPipeline(caustics_vert, caustics_frag, kLightFormat, DepthUse::none, true, 8, uv);
  // The sky is drawn first, behind everything, without testing or writing depth.
  sky_ = createPipeline(sky_vert, sky_frag, desc_.colorFormat, DepthUse::attachedOnly, false, 0, {});
  terrainPipeline_ =
      createPipeline(terrain_vert, terrain_frag, desc_.colorFormat, DepthUse::testAndWrite, false, 8, uv);
  boat_ = createPipeline(boat_vert, boat_frag, desc_.colorFormat, DepthUse::testAndWrite, false, 24, hull);
  water_ = createPipeline(water_vert, water_frag, desc_.colorFormat, DepthUse::testAndWrite, false, 8, uv);
  normalsPipeline_ = createPipeline(sky_vert, water_normals_frag, kNormalFormat, DepthUse::none, false, 0, {});
}

glm::mat4 viewProjection(glm::vec3 cameraPosition, glm::vec3 cameraTarget, VkExtent2D extent, float verticalFovDegrees) {
  const float aspect = float(extent.width) / float(extent.height);
  glm::mat4 projection = glm::perspective(glm::radians(verticalFovDegrees), aspect, 0.02f, 20.0f);
  projection[1][1] *= -1.0f;  // Vulkan's y points down
  return projection * glm::lookAt(cameraPosition, cameraTarget, glm::vec3(0, 1, 0));
}

void PondRenderer::record(VkCommandBuffer cmd, uint32_t slot, const PondFrame& frame, VkImageView target) {
  // Uniforms for this slot (its previous use finished: the caller waited for it).
  gpu::PondUniforms uniforms{};
  uniforms.viewProjection =
      viewProjection(frame.cameraPosition, frame.cameraTarget, desc_.extent, frame.verticalFovDegrees);
  const glm::vec2 heading = frame.boat.heading;
  glm::mat4 boat(1.0f);
  boat[0] = glm::vec4(heading.x, 0, heading.y, 0);   // bow (+x in the boat frame) along the heading
  boat[2] = glm::vec4(-heading.y, 0, heading.x, 0);  // port side
  boat[3] = glm::vec4(frame.boat.position.x, kWaterLevel, frame.boat.position.y, 1);
  uniforms.boatModel = boat;
  uniforms.cameraPosition = glm::vec4(frame.cameraPosition, frame.seconds);
  uniforms.sunDirection = glm::vec4(glm::normalize(glm::vec3(0.25f, 0.32f, -1.0f)), 2.2f);
  uniforms.water = glm::vec4(kHalfExtent, kWaterLevel, frame.specularExponent, 1.0f);
  uniforms.caustics = glm::vec4(1.0f, 1.333f, kTerrainHalfExtent, frame.toksvigHighlight ? 1.0f : 0.0f);
  std::memcpy(uniforms_[slot].mapped, &uniforms, sizeof(uniforms));

  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout_, 0, 1, &sets_[slot], 0, nullptr);
  const VkDeviceSize zero = 0;

  // 1. The water's normal map, then its Toksvig mip chain (glint records its own barriers; it hands the
  //    chain over sampled by the vertex and fragment stages, and the normal map back as kNormalsRead).
  imageBarrier(cmd, waterNormals_.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
               VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, normalsWritten_ ? kNormalsRead.stages : VK_PIPELINE_STAGE_2_NONE,
               VK_ACCESS_2_NONE, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
  VkRenderingAttachmentInfo normals{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  normals.imageView = waterNormals_.view;
  normals.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  normals.loadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
  normals.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  VkRenderingInfo normalsPass{VK_STRUCTURE_TYPE_RENDERING_INFO};
  normalsPass.renderArea = {{0, 0}, {desc_.waterGridSize, desc_.waterGridSize}};
  normalsPass.layerCount = 1;
  normalsPass.colorAttachmentCount = 1;
  normalsPass.pColorAttachments = &normals;
  vkCmdBeginRendering(cmd, &normalsPass);
  const VkViewport normalsViewport{0, 0, float(desc_.waterGridSize), float(desc_.waterGridSize), 0, 1};
  const VkRect2D normalsScissor{{0, 0}, {desc_.waterGridSize, desc_.waterGridSize}};
  vkCmdSetViewport(cmd, 0, 1, &normalsViewport);
  vkCmdSetScissor(cmd, 0, 1, &normalsScissor);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, normalsPipeline_);
  vkCmdDraw(cmd, 3, 1, 0, 0);
  vkCmdEndRendering(cmd);
  glint::ToksvigMipRecordDesc mips;
  mips.sourceBefore = kNormalsWritten;
  mips.sourceAfter = kNormalsRead;
  mips.outputsAfter = glint::kSampledByVertexAndFragment;
  if (glint::Status status = normalMips_->record(cmd, mips); !status) throw std::runtime_error(status.message());
  normalsWritten_ = true;
  // glint's record clobbered the bound descriptor set (compute and graphics share none, but keep it
  // explicit): bind ours again for the graphics passes.
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout_, 0, 1, &sets_[slot], 0, nullptr);

  // 2. Caustics: light on the floor, in floor space. The previous frame's fragment reads come first.
  imageBarrier(cmd, caustics_.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
               VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
               VK_ACCESS_2_NONE, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
               VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT);
  VkRenderingAttachmentInfo light{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  light.imageView = caustics_.view;
  light.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  light.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
  light.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  VkRenderingInfo causticsPass{VK_STRUCTURE_TYPE_RENDERING_INFO};
  causticsPass.renderArea = {{0, 0}, {desc_.causticsSize, desc_.causticsSize}};
  causticsPass.layerCount = 1;
  causticsPass.colorAttachmentCount = 1;
  causticsPass.pColorAttachments = &light;
  vkCmdBeginRendering(cmd, &causticsPass);
  const VkViewport lightViewport{0, 0, float(desc_.causticsSize), float(desc_.causticsSize), 0, 1};
  const VkRect2D lightScissor{{0, 0}, {desc_.causticsSize, desc_.causticsSize}};
  vkCmdSetViewport(cmd, 0, 1, &lightViewport);
  vkCmdSetScissor(cmd, 0, 1, &lightScissor);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, causticsPipeline_);
  vkCmdBindVertexBuffers(cmd, 0, 1, &waterGrid_.buffer, &zero);
  vkCmdBindIndexBuffer(cmd, waterIndices_.buffer, 0, VK_INDEX_TYPE_UINT32);
  vkCmdDrawIndexed(cmd, waterIndexCount_, 1, 0, 0, 0);
  vkCmdEndRendering(cmd);
  imageBarrier(cmd, caustics_.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
               VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
               VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
               VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);

  // 3. The scene.
  imageBarrier(cmd, depth_.image, VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
               VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
               VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
               VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
               VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT);
  VkRenderingAttachmentInfo color{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  color.imageView = target;
  color.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  color.loadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;  // the sky covers every pixel
  color.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  VkRenderingAttachmentInfo depth{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  depth.imageView = depth_.view;
  depth.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
  depth.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
  depth.storeOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
  depth.clearValue.depthStencil = {1.0f, 0};
  VkRenderingInfo scenePass{VK_STRUCTURE_TYPE_RENDERING_INFO};
  scenePass.renderArea = {{0, 0}, desc_.extent};
  scenePass.layerCount = 1;
  scenePass.colorAttachmentCount = 1;
  scenePass.pColorAttachments = &color;
  scenePass.pDepthAttachment = &depth;
  vkCmdBeginRendering(cmd, &scenePass);
  const VkViewport viewport{0, 0, float(desc_.extent.width), float(desc_.extent.height), 0, 1};
  const VkRect2D scissor{{0, 0}, desc_.extent};
  vkCmdSetViewport(cmd, 0, 1, &viewport);
  vkCmdSetScissor(cmd, 0, 1, &scissor);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, sky_);
  vkCmdDraw(cmd, 3, 1, 0, 0);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, terrainPipeline_);
  vkCmdBindVertexBuffers(cmd, 0, 1, &terrainGrid_.buffer, &zero);
  vkCmdBindIndexBuffer(cmd, terrainIndices_.buffer, 0, VK_INDEX_TYPE_UINT32);
  vkCmdDrawIndexed(cmd, terrainIndexCount_, 1, 0, 0, 0);
  if (frame.showBoat) {
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, boat_);
    vkCmdBindVertexBuffers(cmd, 0, 1, &boatVertices_.buffer, &zero);
    vkCmdDraw(cmd, boatVertexCount_, 1, 0, 0);
  }
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, water_);
  vkCmdBindVertexBuffers(cmd, 0, 1, &waterGrid_.buffer, &zero);
  vkCmdBindIndexBuffer(cmd, waterIndices_.buffer, 0, VK_INDEX_TYPE_UINT32);
  vkCmdDrawIndexed(cmd, waterIndexCount_, 1, 0, 0, 0);
  vkCmdEndRendering(cmd);
}

}  // namespace pond

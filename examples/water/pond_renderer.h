// The pond demo's renderer: how an engine draws a WaveSim surface. Vulkan 1.3, dynamic rendering.
//
// Per frame: the water's normals into a normal map whose mip chain glint::ToksvigMipGenerator averages
// (for the sun's highlight), a caustics pass (the water grid's refracted sun rays projected onto the
// floor, additively blended into a floor-space light texture), then one colour pass: sky, terrain, boat, and the water
// plane displaced in its vertex shader by the published surface texture (sampled at the vertex's uv),
// shaded per pixel with Fresnel between the reflected sky and the refracted, caustic-lit floor.
#pragma once

#include <glint/headless.h>
#include <glint/toksvig_mip_generator.h>

#include <glm/glm.hpp>

#include <cstdint>
#include <optional>
#include <vector>

#include "gpu_objects.h"
#include "pond_scene.h"

namespace pond {

struct PondRendererDesc {
  VkFormat colorFormat = VK_FORMAT_R8G8B8A8_SRGB;
  VkExtent2D extent{1280, 720};
  uint32_t framesInFlight = 2;
  // WaveSim's published surface: sampled in the vertex and fragment stages.
  VkImageView surfaceView = VK_NULL_HANDLE;
  VkSampler surfaceSampler = VK_NULL_HANDLE;
  uint32_t waterGridSize = 128;  // vertices per side of the water plane
  uint32_t terrainSize = 256;
  uint32_t causticsSize = 512;
};

struct PondFrame {
  glm::vec3 cameraPosition{0.0f, 0.95f, 1.75f};
  glm::vec3 cameraTarget{0.0f, -0.18f, -0.05f};
  float verticalFovDegrees = 50.0f;
  float seconds = 0.0f;
  BoatPose boat{};
  bool showBoat = true;
  bool toksvigHighlight = true;  // the sun's highlight through the Toksvig-filtered normal mips
  float specularExponent = 220.0f;
};

// The camera's view-projection (Vulkan clip space: y down, depth 0..1).
glm::mat4 viewProjection(glm::vec3 cameraPosition, glm::vec3 cameraTarget, VkExtent2D extent,
                         float verticalFovDegrees = 50.0f);

class PondRenderer {
 public:
  // `uploader` is used once, to upload the meshes and the terrain.
  PondRenderer(glint::HeadlessDevice& uploader, const PondRendererDesc& desc);
  ~PondRenderer();
  PondRenderer(const PondRenderer&) = delete;
  PondRenderer& operator=(const PondRenderer&) = delete;

  // Records the frame into `target`, which must be in COLOR_ATTACHMENT_OPTIMAL with its previous
  // writes/reads made available to COLOR_ATTACHMENT_OUTPUT; it is left there. `slot` picks the
  // per-frame uniform buffer (0 .. framesInFlight-1): the caller guarantees the slot's last use finished.
  void record(VkCommandBuffer cmd, uint32_t slot, const PondFrame& frame, VkImageView target);

  const PondRendererDesc& desc() const { return desc_; }

 private:
  enum class DepthUse { none, attachedOnly, testAndWrite };
  void createPipelines();
  VkPipeline createPipeline(std::span<const uint32_t> vertex, std::span<const uint32_t> fragment,
                            VkFormat colorFormat, DepthUse depth, bool additive, uint32_t vertexStride,
                            std::span<const VkVertexInputAttributeDescription> attributes);

  PondRendererDesc desc_;
  VkDevice device_;
  GpuObjects objects_;
  GpuImage terrain_, caustics_, depth_, waterNormals_;
  std::optional<glint::ToksvigMipGenerator> normalMips_;
  VkSampler trilinear_ = VK_NULL_HANDLE;
  GpuBuffer waterGrid_, waterIndices_, terrainGrid_, terrainIndices_, boatVertices_;
  uint32_t waterIndexCount_ = 0, terrainIndexCount_ = 0, boatVertexCount_ = 0;
  std::vector<GpuBuffer> uniforms_;
  VkSampler linearClamp_ = VK_NULL_HANDLE;
  VkDescriptorSetLayout setLayout_ = VK_NULL_HANDLE;
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
  VkDescriptorPool pool_ = VK_NULL_HANDLE;
  std::vector<VkDescriptorSet> sets_;
  VkPipeline causticsPipeline_ = VK_NULL_HANDLE, sky_ = VK_NULL_HANDLE, terrainPipeline_ = VK_NULL_HANDLE,
             boat_ = VK_NULL_HANDLE, water_ = VK_NULL_HANDLE, normalsPipeline_ = VK_NULL_HANDLE;
  bool normalsWritten_ = false;
};

}  // namespace pond

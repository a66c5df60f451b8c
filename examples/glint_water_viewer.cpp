// glint-water-viewer: the pond in a real window (GLFW + a Vulkan swapchain), with a Dear ImGui panel.
//
//   left drag: orbit      scroll: zoom      left click: a drop where you click
//   R: rain on/off        B: boat on/off    space: pause      Esc: quit
//
// --frames N renders N frames and exits (for tests); --screenshot-frame K writes a marker file after
// frame K and shows that frame until the marker is removed, so that a test can capture the window.
#include <glint/headless.h>

#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_vulkan.h>
#include <glm/gtc/matrix_transform.hpp>
#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "glint_water_viewer_options.h"
#include "water/frame_timer.h"
#include "water/pond_frame.h"
#include "water/pond_renderer.h"
#include "water/pond_simulation.h"

namespace {

using pond::check;

// An acquire or present result: a suboptimal swapchain still presents (the window keeps its size, so it
// is not recreated); an out-of-date one cannot, and ends the viewer with that reason.
void checkPresent(VkResult result, const char* what) {
  if (result == VK_SUBOPTIMAL_KHR) return;
  if (result == VK_ERROR_OUT_OF_DATE_KHR)
    throw std::runtime_error(std::string(what) + ": the window's surface changed under its fixed-size swapchain "
                             "(VK_ERROR_OUT_OF_DATE_KHR)");
  check(result, what);
}

struct Swapchain {
  VkSwapchainKHR swapchain = VK_NULL_HANDLE;
  VkFormat format = VK_FORMAT_UNDEFINED;
  VkExtent2D extent{};
  std::vector<VkImage> images;
  std::vector<VkImageView> views;
  std::vector<VkFramebuffer> framebuffers;  // for the ImGui render pass
  std::vector<VkSemaphore> renderDone;      // one per image: presentation waits on it
};

Swapchain createSwapchain(glint::HeadlessDevice& device, VkSurfaceKHR surface, VkExtent2D wanted) {
  Swapchain out;
  VkSurfaceCapabilitiesKHR caps;
  check(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(device.physicalDevice(), surface, &caps), "surface capabilities");
  uint32_t count = 0;
  vkGetPhysicalDeviceSurfaceFormatsKHR(device.physicalDevice(), surface, &count, nullptr);
  std::vector<VkSurfaceFormatKHR> formats(count);
  vkGetPhysicalDeviceSurfaceFormatsKHR(device.physicalDevice(), surface, &count, formats.data());
  VkSurfaceFormatKHR chosen = formats[0];
  for (const VkSurfaceFormatKHR& f : formats)
    if ((f.format == VK_FORMAT_B8G8R8A8_SRGB || f.format == VK_FORMAT_R8G8B8A8_SRGB) &&
        f.colorSpace == VK_COLOR_SPACE_SRGB_NONLINEAR_KHR)
      chosen = f;
  out.format = chosen.format;
  out.extent = caps.currentExtent.width != UINT32_MAX ? caps.currentExtent : wanted;
  VkSwapchainCreateInfoKHR info{VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR};
  info.surface = surface;
  info.minImageCount = std::max(caps.minImageCount, 3u);
  if (caps.maxImageCount != 0) info.minImageCount = std::min(info.minImageCount, caps.maxImageCount);
  info.imageFormat = chosen.format;
  info.imageColorSpace = chosen.colorSpace;
  info.imageExtent = out.extent;
  info.imageArrayLayers = 1;
  info.imageUsage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT;
  info.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
  info.preTransform = caps.currentTransform;
  info.compositeAlpha = VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR;
  info.presentMode = VK_PRESENT_MODE_FIFO_KHR;
  info.clipped = VK_TRUE;
  check(vkCreateSwapchainKHR(device.device(), &info, nullptr, &out.swapchain), "vkCreateSwapchainKHR");
  vkGetSwapchainImagesKHR(device.device(), out.swapchain, &count, nullptr);
  out.images.resize(count);
  vkGetSwapchainImagesKHR(device.device(), out.swapchain, &count, out.images.data());
  for (VkImage image : out.images) {
    VkImageViewCreateInfo view{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    view.image = image;
    view.viewType = VK_IMAGE_VIEW_TYPE_2D;
    view.format = out.format;
    view.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    VkImageView handle;
    check(vkCreateImageView(device.device(), &view, nullptr, &handle), "vkCreateImageView");
    out.views.push_back(handle);
    VkSemaphoreCreateInfo semaphore{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
    VkSemaphore done;
    check(vkCreateSemaphore(device.device(), &semaphore, nullptr, &done), "vkCreateSemaphore");
    out.renderDone.push_back(done);
  }
  return out;
}

// ImGui 1.86 draws inside a render pass: one subpass that loads the finished scene and ends in the
// layout the presentation engine wants.
VkRenderPass createOverlayPass(VkDevice device, VkFormat format) {
  VkAttachmentDescription color{};
  color.format = format;
  color.samples = VK_SAMPLE_COUNT_1_BIT;
  color.loadOp = VK_ATTACHMENT_LOAD_OP_LOAD;
  color.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  color.stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
  color.stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
  color.initialLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  color.finalLayout = VK_IMAGE_LAYOUT_PRESENT_SRC_KHR;
  VkAttachmentReference reference{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
  VkSubpassDescription subpass{};
  subpass.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
  subpass.colorAttachmentCount = 1;
  subpass.pColorAttachments = &reference;
  VkSubpassDependency dependency{};
  dependency.srcSubpass = VK_SUBPASS_EXTERNAL;
  dependency.dstSubpass = 0;
  dependency.srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
  dependency.srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
  dependency.dstStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
  dependency.dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
  VkRenderPassCreateInfo info{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
  info.attachmentCount = 1;
  info.pAttachments = &color;
  info.subpassCount = 1;
  info.pSubpasses = &subpass;
  info.dependencyCount = 1;
  info.pDependencies = &dependency;
  VkRenderPass pass;
  check(vkCreateRenderPass(device, &info, nullptr, &pass), "vkCreateRenderPass");
  return pass;
}

// Starts where glint-water's fixed camera is (pond::PondFrame's defaults).
struct OrbitCamera {
  float yaw = 0.0f;     // radians around +y; 0 looks along -z
  float pitch = 0.56f;  // radians above the horizon
  float distance = 2.13f;
  glm::vec3 target{0.0f, -0.18f, -0.05f};
  glm::vec3 position() const {
    return target + distance * glm::vec3(std::sin(yaw) * std::cos(pitch), std::sin(pitch), std::cos(yaw) * std::cos(pitch));
  }
};

struct Input {
  OrbitCamera camera;
  bool dragging = false;
  bool moved = false;
  double lastX = 0, lastY = 0;
  bool clicked = false;
  double clickX = 0, clickY = 0;
  float zoom = 0;
};

Input* g_input = nullptr;

// Keys the viewer handles itself (ImGui 1.86 has no named letter keys); ImGui still sees every key.
struct Keys {
  bool rain = false, boat = false, pause = false, quit = false;
};
Keys g_keys;

void onKey(GLFWwindow* window, int key, int scancode, int action, int mods) {
  ImGui_ImplGlfw_KeyCallback(window, key, scancode, action, mods);
  if (action != GLFW_PRESS || ImGui::GetIO().WantCaptureKeyboard) return;
  if (key == GLFW_KEY_R) g_keys.rain = true;
  if (key == GLFW_KEY_B) g_keys.boat = true;
  if (key == GLFW_KEY_SPACE) g_keys.pause = true;
  if (key == GLFW_KEY_ESCAPE) g_keys.quit = true;
}

void onMouseButton(GLFWwindow* window, int button, int action, int mods) {
  ImGui_ImplGlfw_MouseButtonCallback(window, button, action, mods);
  if (ImGui::GetIO().WantCaptureMouse || button != GLFW_MOUSE_BUTTON_LEFT) return;
  if (action == GLFW_PRESS) {
    g_input->dragging = true;
    g_input->moved = false;
    glfwGetCursorPos(window, &g_input->lastX, &g_input->lastY);
  } else if (action == GLFW_RELEASE) {
    if (!g_input->moved) {
      g_input->clicked = true;
      glfwGetCursorPos(window, &g_input->clickX, &g_input->clickY);
      // The cursor is in screen coordinates, the pick in the swapchain's pixels: they differ by the
      // display's content scale (2 on many HiDPI set-ups).
      int windowWidth = 0, windowHeight = 0, pixelWidth = 0, pixelHeight = 0;
      glfwGetWindowSize(window, &windowWidth, &windowHeight);
      glfwGetFramebufferSize(window, &pixelWidth, &pixelHeight);
      if (windowWidth > 0 && windowHeight > 0) {
        g_input->clickX *= double(pixelWidth) / windowWidth;
        g_input->clickY *= double(pixelHeight) / windowHeight;
      }
    }
    g_input->dragging = false;
  }
}

void onCursor(GLFWwindow* window, double x, double y) {
  if (!g_input->dragging) return;
  const double dx = x - g_input->lastX, dy = y - g_input->lastY;
  if (std::abs(dx) + std::abs(dy) > 2) g_input->moved = true;
  g_input->camera.yaw -= float(dx) * 0.006f;
  g_input->camera.pitch = std::clamp(g_input->camera.pitch + float(dy) * 0.004f, 0.08f, 1.45f);
  g_input->lastX = x;
  g_input->lastY = y;
}

void onScroll(GLFWwindow* window, double x, double y) {
  ImGui_ImplGlfw_ScrollCallback(window, x, y);
  if (ImGui::GetIO().WantCaptureMouse) return;
  g_input->camera.distance = std::clamp(g_input->camera.distance * float(std::pow(0.9, y)), 0.6f, 6.0f);
}

// Where a click lands on the water plane (y = 0), if it does.
bool pickWater(const OrbitCamera& camera, const pond::PondRenderer& renderer, double x, double y, glm::vec2& xz) {
  const VkExtent2D extent = renderer.desc().extent;
  const glm::mat4 viewProjection = pond::viewProjection(camera.position(), camera.target, extent);
  const glm::mat4 inverse = glm::inverse(viewProjection);
  const glm::vec2 ndc(float(x) / float(extent.width) * 2.0f - 1.0f, float(y) / float(extent.height) * 2.0f - 1.0f);
  glm::vec4 near = inverse * glm::vec4(ndc, 0.0f, 1.0f), far = inverse * glm::vec4(ndc, 1.0f, 1.0f);
  const glm::vec3 a = glm::vec3(near) / near.w, b = glm::vec3(far) / far.w;
  if ((a.y - pond::kWaterLevel) * (b.y - pond::kWaterLevel) > 0) return false;
  const float t = (a.y - pond::kWaterLevel) / (a.y - b.y);
  xz = glm::vec2(a.x + t * (b.x - a.x), a.z + t * (b.z - a.z));
  return std::abs(xz.x) < pond::kHalfExtent && std::abs(xz.y) < pond::kHalfExtent;
}

}  // namespace

int main(int argc, char** argv) {
  glint::tools::WaterViewerOptions options;
  const glint::tools::ParseOutcome parsed = glint::tools::parseWaterViewerArguments(
      std::vector<std::string>(argv + 1, argv + argc), options, std::cout, std::cerr);
  if (!parsed.run) return parsed.exitCode;

  try {
    if (!glfwInit()) throw std::runtime_error("glfwInit failed (no display? set DISPLAY or run under Xvfb)");
    glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
    glfwWindowHint(GLFW_RESIZABLE, GLFW_FALSE);
    GLFWwindow* window = glfwCreateWindow(int(options.width), int(options.height), "glint pond", nullptr, nullptr);
    if (window == nullptr) throw std::runtime_error("glfwCreateWindow failed");

    uint32_t extensionCount = 0;
    const char** extensions = glfwGetRequiredInstanceExtensions(&extensionCount);
    glint::HeadlessDesc desc;
    desc.validation = options.validation;
    desc.device = options.device;
    desc.instanceExtensions.assign(extensions, extensions + extensionCount);
    desc.deviceExtensions = {VK_KHR_SWAPCHAIN_EXTENSION_NAME};
    glint::Result<glint::HeadlessDevice> created = glint::HeadlessDevice::create(desc);
    if (!created) throw std::runtime_error(created.message());
    glint::HeadlessDevice& gpu = created.value();
    VkDevice vkDevice = gpu.device();

    VkSurfaceKHR surface;
    check(glfwCreateWindowSurface(gpu.instance(), window, nullptr, &surface), "glfwCreateWindowSurface");
    VkBool32 presentable = VK_FALSE;
    vkGetPhysicalDeviceSurfaceSupportKHR(gpu.physicalDevice(), gpu.queueFamilyIndex(), surface, &presentable);
    if (!presentable) throw std::runtime_error("the device's queue cannot present to this window");
    Swapchain swapchain = createSwapchain(gpu, surface, {options.width, options.height});

    constexpr uint32_t kFramesInFlight = 2;
    pond::PondSimulationDesc simulationDesc;
    simulationDesc.gridSize = options.grid;
    simulationDesc.framesInFlight = kFramesInFlight;
    pond::PondSimulation simulation(gpu.context(), simulationDesc);
    pond::PondRendererDesc rendererDesc;
    rendererDesc.colorFormat = swapchain.format;
    rendererDesc.extent = swapchain.extent;
    rendererDesc.framesInFlight = kFramesInFlight;
    rendererDesc.surfaceView = simulation.surface().view;
    rendererDesc.surfaceSampler = simulation.surface().sampler;
    rendererDesc.waterGridSize = options.grid;
    pond::PondRenderer renderer(gpu, rendererDesc);
    pond::FrameTimer timer(gpu, kFramesInFlight);

    // Dear ImGui.
    VkRenderPass overlayPass = createOverlayPass(vkDevice, swapchain.format);
    for (VkImageView view : swapchain.views) {
      VkFramebufferCreateInfo info{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
      info.renderPass = overlayPass;
      info.attachmentCount = 1;
      info.pAttachments = &view;
      info.width = swapchain.extent.width;
      info.height = swapchain.extent.height;
      info.layers = 1;
      VkFramebuffer framebuffer;
      check(vkCreateFramebuffer(vkDevice, &info, nullptr, &framebuffer), "vkCreateFramebuffer");
      swapchain.framebuffers.push_back(framebuffer);
    }
    const VkDescriptorPoolSize uiSizes[] = {{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 16}};
    VkDescriptorPoolCreateInfo uiPoolInfo{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    uiPoolInfo.flags = VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT;
    uiPoolInfo.maxSets = 16;
    uiPoolInfo.poolSizeCount = 1;
    uiPoolInfo.pPoolSizes = uiSizes;
    VkDescriptorPool uiPool;
    check(vkCreateDescriptorPool(vkDevice, &uiPoolInfo, nullptr, &uiPool), "vkCreateDescriptorPool");
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;
    ImGui::StyleColorsDark();
    ImGui_ImplGlfw_InitForVulkan(window, false);  // our callbacks forward to ImGui's
    Input input;
    g_input = &input;
    glfwSetMouseButtonCallback(window, onMouseButton);
    glfwSetCursorPosCallback(window, onCursor);
    glfwSetScrollCallback(window, onScroll);
    glfwSetKeyCallback(window, onKey);
    glfwSetCharCallback(window, ImGui_ImplGlfw_CharCallback);
    ImGui_ImplVulkan_InitInfo ui{};
    ui.Instance = gpu.instance();
    ui.PhysicalDevice = gpu.physicalDevice();
    ui.Device = vkDevice;
    ui.QueueFamily = gpu.queueFamilyIndex();
    ui.Queue = gpu.queue();
    ui.DescriptorPool = uiPool;
    ui.MinImageCount = 2;
    ui.ImageCount = uint32_t(swapchain.images.size());
    ui.MSAASamples = VK_SAMPLE_COUNT_1_BIT;
    ImGui_ImplVulkan_Init(&ui, overlayPass);
    glint::Status fonts = gpu.submit([](VkCommandBuffer cmd) { ImGui_ImplVulkan_CreateFontsTexture(cmd); });
    if (!fonts) throw std::runtime_error(fonts.message());
    ImGui_ImplVulkan_DestroyFontUploadObjects();

    // Per frame in flight: a command buffer, a fence and the semaphore the acquire signals.
    struct Slot : pond::FrameSlot {
      VkSemaphore acquired = VK_NULL_HANDLE;
    };
    std::vector<Slot> slots(kFramesInFlight);
    for (Slot& slot : slots) {
      static_cast<pond::FrameSlot&>(slot) = pond::createFrameSlot(vkDevice, gpu.queueFamilyIndex());
      VkSemaphoreCreateInfo semaphore{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
      check(vkCreateSemaphore(vkDevice, &semaphore, nullptr, &slot.acquired), "vkCreateSemaphore");
    }

    bool paused = false, markerWritten = false, toksvig = true;
    float waveSpeed = simulation.desc().waveSpeed, damping = simulation.desc().dampingPerSecond;
    std::string physicsError;
    auto last = std::chrono::steady_clock::now();
    float seconds = 0.0f;
    const uint32_t frames = options.frames;  // 0: until the window closes
    const pond::IdleOnExit idle(vkDevice);  // an exception below leaves frames in flight
    for (uint32_t frame = 0; !glfwWindowShouldClose(window) && (frames == 0 || frame < frames); ++frame) {
      glfwPollEvents();
      const auto now = std::chrono::steady_clock::now();
      const float elapsed = frames != 0 ? 1.0f / 60.0f : std::min(std::chrono::duration<float>(now - last).count(), 0.1f);
      last = now;
      if (g_keys.rain) simulation.setRain(!simulation.rain());
      if (g_keys.boat) simulation.setBoat(!simulation.boat());
      if (g_keys.pause) paused = !paused;
      if (g_keys.quit) glfwSetWindowShouldClose(window, GLFW_TRUE);
      g_keys = {};
      glm::vec2 picked;
      if (input.clicked && pickWater(input.camera, renderer, input.clickX, input.clickY, picked))
        simulation.addDrop(picked, 1.0f);
      input.clicked = false;

      Slot& slot = slots[frame % kFramesInFlight];
      pond::waitForSlot(vkDevice, slot);
      uint32_t imageIndex = 0;
      checkPresent(vkAcquireNextImageKHR(vkDevice, swapchain.swapchain, UINT64_MAX, slot.acquired, VK_NULL_HANDLE,
                                         &imageIndex),
                   "vkAcquireNextImageKHR");
      const pond::StageTimes times = timer.collect(frame % kFramesInFlight);  // this slot's previous frame

      ImGui_ImplVulkan_NewFrame();
      ImGui_ImplGlfw_NewFrame();
      ImGui::NewFrame();
      ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_Once);
      ImGui::SetNextWindowCollapsed(swapchain.extent.width < 900, ImGuiCond_Once);  // small windows: the water first
      ImGui::Begin("glint WaveSim");
      ImGui::Text("%s", gpu.deviceName().c_str());
      ImGui::Text("GPU ms: simulation %.3f  publish %.3f  draw %.2f", times.simulation, times.publish, times.draw);
      glint::WaveSim& wave = simulation.sim();
      ImGui::Text("grid %u x %u, k = %.3f, %.0f steps/s, damping %.4f per step", simulation.desc().gridSize,
                  simulation.desc().gridSize, wave.courantSquared(), wave.stepRate(), wave.dampingPerStep());
      ImGui::Text("steps recorded %llu, non-finite cells reset %u", (unsigned long long)wave.stepsRecorded(),
                  wave.nonFiniteCells());
      // Physics from the panel: setPhysics validates like create, so a speed over the bound is refused.
      if (ImGui::SliderFloat("wave speed", &waveSpeed, 0.02f, 1.2f) ||
          ImGui::SliderFloat("damping /s", &damping, 0.0f, 3.0f)) {
        if (glint::Status status = wave.setPhysics(waveSpeed, damping); !status) physicsError = status.message();
        else physicsError.clear();
      }
      if (!physicsError.empty()) ImGui::TextWrapped("%s", physicsError.c_str());
      ImGui::Checkbox("Toksvig highlight", &toksvig);
      bool rain = simulation.rain(), boat = simulation.boat();
      if (ImGui::Checkbox("rain (R)", &rain)) simulation.setRain(rain);
      ImGui::SameLine();
      if (ImGui::Checkbox("boat (B)", &boat)) simulation.setBoat(boat);
      ImGui::Checkbox("paused (space)", &paused);
      ImGui::Text("drag: orbit, click: drop, scroll: zoom");
      ImGui::End();
      ImGui::Render();

      if (!paused) seconds += elapsed;
      pond::beginFrame(vkDevice, slot);
      pond::PondFrame view;
      view.cameraPosition = input.camera.position();
      view.cameraTarget = input.camera.target;
      view.toksvigHighlight = toksvig;
      // The acquire semaphore is waited on at colour output, so the target's barrier chains after it.
      const pond::FrameTarget target{swapchain.images[imageIndex], swapchain.views[imageIndex],
                                     VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_NONE};
      pond::recordFrame(slot.cmd, frame % kFramesInFlight, simulation, renderer, timer, paused ? 0.0f : elapsed,
                        seconds, view, target);
      VkRenderPassBeginInfo overlay{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
      overlay.renderPass = overlayPass;
      overlay.framebuffer = swapchain.framebuffers[imageIndex];
      overlay.renderArea = {{0, 0}, swapchain.extent};
      vkCmdBeginRenderPass(slot.cmd, &overlay, VK_SUBPASS_CONTENTS_INLINE);
      ImGui_ImplVulkan_RenderDrawData(ImGui::GetDrawData(), slot.cmd);
      vkCmdEndRenderPass(slot.cmd);
      check(vkEndCommandBuffer(slot.cmd), "vkEndCommandBuffer");

      const VkPipelineStageFlags waitStage = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
      VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
      submit.waitSemaphoreCount = 1;
      submit.pWaitSemaphores = &slot.acquired;
      submit.pWaitDstStageMask = &waitStage;
      submit.commandBufferCount = 1;
      submit.pCommandBuffers = &slot.cmd;
      submit.signalSemaphoreCount = 1;
      submit.pSignalSemaphores = &swapchain.renderDone[imageIndex];
      check(vkQueueSubmit(gpu.queue(), 1, &submit, slot.fence), "vkQueueSubmit");
      VkPresentInfoKHR present{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
      present.waitSemaphoreCount = 1;
      present.pWaitSemaphores = &swapchain.renderDone[imageIndex];
      present.swapchainCount = 1;
      present.pSwapchains = &swapchain.swapchain;
      present.pImageIndices = &imageIndex;
      checkPresent(vkQueuePresentKHR(gpu.queue(), &present), "vkQueuePresentKHR");

      const uint32_t shot = options.screenshotFrame;
      if (!markerWritten && shot != 0 && frame + 1 >= shot && !options.marker.empty()) {
        vkQueueWaitIdle(gpu.queue());  // the frame is on screen before the test captures it
        std::ofstream marker(options.marker);
        marker << frame + 1 << "\n";
        marker.close();
        if (!marker) throw std::runtime_error("--marker " + options.marker + ": cannot write");
        markerWritten = true;
        // Hold the frame (no new one is drawn) until the test has captured it and removed the marker,
        // for a minute at most, or until the window is closed or Esc pressed.
        const auto held = std::chrono::steady_clock::now();
        std::error_code error;
        while (std::filesystem::exists(options.marker, error) && !glfwWindowShouldClose(window) && !g_keys.quit &&
               std::chrono::steady_clock::now() - held < std::chrono::seconds(60))
          glfwWaitEventsTimeout(0.05);
      }
    }

    vkDeviceWaitIdle(vkDevice);
    ImGui_ImplVulkan_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
    for (Slot& slot : slots) {
      vkDestroySemaphore(vkDevice, slot.acquired, nullptr);
      pond::destroy(vkDevice, slot);
    }
    vkDestroyDescriptorPool(vkDevice, uiPool, nullptr);
    for (VkFramebuffer framebuffer : swapchain.framebuffers) vkDestroyFramebuffer(vkDevice, framebuffer, nullptr);
    vkDestroyRenderPass(vkDevice, overlayPass, nullptr);
    for (size_t i = 0; i < swapchain.views.size(); ++i) {
      vkDestroyImageView(vkDevice, swapchain.views[i], nullptr);
      vkDestroySemaphore(vkDevice, swapchain.renderDone[i], nullptr);
    }
    vkDestroySwapchainKHR(vkDevice, swapchain.swapchain, nullptr);
    vkDestroySurfaceKHR(gpu.instance(), surface, nullptr);
    const uint32_t messages = gpu.validationMessageCount();
    glfwDestroyWindow(window);
    glfwTerminate();
    if (options.validation && messages != 0) {
      std::fprintf(stderr, "glint-water-viewer: %u validation message(s)\n", messages);
      return 1;
    }
    return 0;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "glint-water-viewer: %s\n", error.what());
    return 1;
  }
}

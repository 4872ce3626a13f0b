// The demo window: GLFW + the engine's frame, scaled onto the swapchain, with the ImGui panel on top.
// One frame in flight: the uniform buffers are rewritten only after the previous frame finished.
#include <vulkan/vulkan.h>  // before GLFW, so it declares glfwCreateWindowSurface
#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_vulkan.h>
#include <imgui.h>

#include <atomic>
#include <filesystem>
#include <chrono>
#include <cmath>
#include <future>
#include <memory>
#include <optional>

#include "app/app.h"
#include "app/bench.h"
#include "app/demo.h"
#include "app/demo_ui.h"
#include "app/editor_tools.h"
#include "app/scene_editor.h"
#include "app/fly_camera.h"
#include "assets/mesh_operands.h"
#include "core/file_io.h"
#include "core/image_io.h"
#include "gpu/pipelines.h"
#include "gpu/swapchain.h"
#include "render/frame.h"
#include "render/static_shaders.h"
#include "scene/scene_json.h"

namespace hybrid {

namespace {

void checkVk(VkResult r) {
  if (r < 0) vkFailed(__FILE__, __LINE__, "ImGui Vulkan backend", r);
}

// The window's one render pass: the frame's output scaled to the window, then the UI over it.
struct UiPass {
  VkRenderPass renderPass = VK_NULL_HANDLE;
  std::vector<VkFramebuffer> framebuffers;
  VkDescriptorPool pool = VK_NULL_HANDLE;  // (ImGui's and the upscale's sets)
  PipelineLayout upscaleLayout;
  VkPipeline upscale = VK_NULL_HANDLE;
  VkDescriptorSet upscaleSet = VK_NULL_HANDLE;
  VkSampler linear = VK_NULL_HANDLE;
};

VkRenderPass createUiRenderPass(Context& ctx, VkFormat format) {
  VkAttachmentDescription color{};
  color.format = format;
  color.samples = VK_SAMPLE_COUNT_1_BIT;
  color.loadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;  // the upscale covers every pixel
  color.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  color.stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
  color.stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
  color.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  color.finalLayout = VK_IMAGE_LAYOUT_PRESENT_SRC_KHR;
  VkAttachmentReference ref{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
  VkSubpassDescription sub{};
  sub.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
  sub.colorAttachmentCount = 1;
  sub.pColorAttachments = &ref;
  VkSubpassDependency dep{};
  dep.srcSubpass = VK_SUBPASS_EXTERNAL;
  // (The swapchain image: after the acquire's wait, at this stage. The frame's output: written by
  // its compute passes, read by the upscale.)
  dep.srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT | VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT;
  dep.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
  dep.dstStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT | VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT;
  dep.dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_SHADER_READ_BIT;
  VkRenderPassCreateInfo ci{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
  ci.attachmentCount = 1;
  ci.pAttachments = &color;
  ci.subpassCount = 1;
  ci.pSubpasses = &sub;
  ci.dependencyCount = 1;
  ci.pDependencies = &dep;
  VkRenderPass rp;
  VK_CHECK(vkCreateRenderPass(ctx.device, &ci, nullptr, &rp));
  return rp;
}

void createFramebuffers(Context& ctx, UiPass& ui, const Swapchain& sc) {
  for (VkFramebuffer f : ui.framebuffers) vkDestroyFramebuffer(ctx.device, f, nullptr);
  ui.framebuffers.clear();
  for (VkImageView v : sc.views) {
    VkFramebufferCreateInfo fi{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
    fi.renderPass = ui.renderPass;
    fi.attachmentCount = 1;
    fi.pAttachments = &v;
    fi.width = sc.extent.width;
    fi.height = sc.extent.height;
    fi.layers = 1;
    VkFramebuffer f;
    VK_CHECK(vkCreateFramebuffer(ctx.device, &fi, nullptr, &f));
    ui.framebuffers.push_back(f);
  }
}

VkExtent2D scaled(VkExtent2D e, float s) {
  return {std::max(1u, uint32_t(std::lround(e.width * s))), std::max(1u, uint32_t(std::lround(e.height * s)))};
}

// The upscale's pipeline, in the UI pass: the window's rectangle, the frame's output sampled.
void createUpscale(Context& ctx, UiPass& ui) {
  ui.upscaleLayout = createPipelineLayout(ctx, {{0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER}}, VK_SHADER_STAGE_FRAGMENT_BIT);
  StaticSpirv vs = staticSpirv(StaticShader::upscale_vert), fs = staticSpirv(StaticShader::upscale_frag);
  GraphicsPipelineDesc d{};
  d.layout = ui.upscaleLayout.layout;
  d.vertex = vs.code, d.vertexBytes = vs.bytes;
  d.fragment = fs.code, d.fragmentBytes = fs.bytes;
  d.colorFormats = {VK_FORMAT_UNDEFINED};  // (one attachment; the render pass gives its format)
  d.renderPass = ui.renderPass;
  ui.upscale = createGraphicsPipeline(ctx, d);
  ui.upscaleSet = allocateSet(ctx, ui.pool, ui.upscaleLayout.setLayout);
  VkSamplerCreateInfo si{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
  si.magFilter = si.minFilter = VK_FILTER_LINEAR;
  si.addressModeU = si.addressModeV = si.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
  VK_CHECK(vkCreateSampler(ctx.device, &si, nullptr, &ui.linear));
}

// The frame's 8-bit output scaled onto the swapchain image, under the UI (in the UI pass).
void drawUpscale(Context& ctx, VkCommandBuffer cmd, UiPass& ui, const Image& ldr, VkExtent2D target) {
  // (The set is rewritten each frame: the frame's output is a new image after a resize, and the
  // last frame that read the set has finished.)
  DescriptorWrites().sampled(0, ldr.view, ui.linear, VK_IMAGE_LAYOUT_GENERAL).apply(ctx, ui.upscaleSet);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, ui.upscale);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, ui.upscaleLayout.layout, 0, 1, &ui.upscaleSet, 0, nullptr);
  setViewport(cmd, target);
  vkCmdDraw(cmd, 6, 1, 0, 0);
}

// What the window shows (the swapchain image after the UI pass, in the frame's command buffer)
// copied to a host buffer, for --window-out.
void copyShownImage(VkCommandBuffer cmd, VkImage shown, VkExtent2D extent, const Buffer& staging) {
  Image image;
  image.image = shown;
  imageBarrier(cmd, image, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
               VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
               VK_PIPELINE_STAGE_2_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_READ_BIT);
  VkBufferImageCopy region{};
  region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  region.imageExtent = {extent.width, extent.height, 1};
  vkCmdCopyImageToBuffer(cmd, shown, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, staging.buffer, 1, &region);
  imageBarrier(cmd, image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR,
               VK_PIPELINE_STAGE_2_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_READ_BIT, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, 0);
}

// The copied pixels as RGBA (the swapchain's may be BGRA), opaque.
Rgba8Image shownImage(const Buffer& staging, VkExtent2D extent, VkFormat format) {
  Rgba8Image out{int(extent.width), int(extent.height), {}};
  const auto* p = static_cast<const uint8_t*>(staging.mapped);
  out.pixels.assign(p, p + size_t(extent.width) * extent.height * 4);
  for (size_t i = 0; i < out.pixels.size(); i += 4) {
    if (format == VK_FORMAT_B8G8R8A8_UNORM) std::swap(out.pixels[i], out.pixels[i + 2]);
    out.pixels[i + 3] = 255;
  }
  return out;
}

// The window's keys under the names scripts use (app/demo_script.h).
int glfwKeyOf(const std::string& name) {
  static const std::pair<const char*, int> keys[] = {
      {"W", GLFW_KEY_W}, {"A", GLFW_KEY_A}, {"S", GLFW_KEY_S}, {"D", GLFW_KEY_D}, {"Q", GLFW_KEY_Q},
      {"E", GLFW_KEY_E}, {"R", GLFW_KEY_R}, {"M", GLFW_KEY_M}, {"UP", GLFW_KEY_UP}, {"DOWN", GLFW_KEY_DOWN},
      {"LEFT", GLFW_KEY_LEFT}, {"RIGHT", GLFW_KEY_RIGHT}, {"SPACE", GLFW_KEY_SPACE}, {"TAB", GLFW_KEY_TAB},
      {"F1", GLFW_KEY_F1}, {"SHIFT", GLFW_KEY_LEFT_SHIFT}, {"P", GLFW_KEY_P}, {"CTRL", GLFW_KEY_LEFT_CONTROL},
      {"Z", GLFW_KEY_Z}, {"Y", GLFW_KEY_Y}, {"N", GLFW_KEY_N}, {"DELETE", GLFW_KEY_DELETE}, {"1", GLFW_KEY_1},
      {"2", GLFW_KEY_2}, {"3", GLFW_KEY_3}, {"L", GLFW_KEY_L}};
  for (auto& [n, k] : keys)
    if (name == n) return k;
  return GLFW_KEY_UNKNOWN;
}

KeyInput windowKeys(GLFWwindow* window, const KeyInput& last, bool enabled) {
  KeyInput k;
  if (!enabled) return k;
  for (const std::string& name : scriptKeyNames())
    if (glfwGetKey(window, glfwKeyOf(name)) == GLFW_PRESS) {
      k.down.insert(name);
      if (!last.down.count(name)) k.pressed.insert(name);
    }
  return k;
}

// Play mode's overlay: the run's timer and state, the frame rate, and (F1) the keys.
void drawGameHud(const Game& game, const DemoStats& stats, const std::string& configuration, bool help,
                 const std::string& error) {
  ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_Always);
  ImGui::Begin("Game", nullptr, ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize |
                                    ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoNav);
  ImGui::Text("%s  %.2f s", gameStateName(game.state()), game.time());
  if (game.spec().parTimeS > 0) ImGui::Text("par %.0f s", game.spec().parTimeS);
  if (!game.spec().checkpoints.empty())
    ImGui::Text("checkpoints %d / %zu", game.checkpointsPassed(), game.spec().checkpoints.size());
  if (game.state() == GameState::won) ImGui::TextColored(ImVec4(0.3f, 1, 0.4f, 1), "Goal! R plays again");
  if (game.state() == GameState::fell) ImGui::TextColored(ImVec4(1, 0.5f, 0.3f, 1), "Fell: back to the checkpoint");
  double gpu = 0;  // (the frame's passes; the rest of the frame time is the window's: upscale, UI, present)
  for (const auto& [pass, ms] : stats.passMs) gpu += ms;
  ImGui::Text("%.1f fps (%.1f ms, the frame's GPU %.1f ms)", stats.frameMs > 0 ? 1000 / stats.frameMs : 0.0, stats.frameMs, gpu);
  ImGui::TextDisabled("%s", configuration.c_str());
  ImGui::TextDisabled("F1 keys");
  if (!error.empty()) ImGui::TextColored(ImVec4(1, 0.4f, 0.4f, 1), "%s", error.c_str());
  if (help) {
    ImGui::Separator();
    ImGui::Text("WASD / arrows  roll (relative to the camera)");
    ImGui::Text("Space          jump (from the ground)");
    ImGui::Text("Q / E, right drag  turn the camera");
    ImGui::Text("R              restart");
    ImGui::Text("Tab            play / edit");
    ImGui::Text("M              march / splat");
    ImGui::Text("F1             these keys");
  }
  ImGui::End();
}

// The gizmo of the selected node, on ImGui's draw list, on the world's axes or the node's own
// (L). Move: an arrow per axis (drag along it) and a square per axis plane (drag in it); rotate: a
// ring per axis (the ring's point under the cursor follows it); scale (uniform, as a distance
// field's scale must be): any handle, by how much farther from the centre the mouse goes. A press
// elsewhere in the view picks the node under the cursor.
struct Gizmo {
  enum class Mode { move, rotate, scale } mode = Mode::move;
  bool local = false;
  int handle = -1;  // being dragged: 0-2 an axis (or its ring), 3-5 the plane normal to axis handle - 3
  glm::dvec2 start{0.0};
  glm::dvec3 origin{0.0}, startPosition{0.0};
  glm::dmat3 startAxes{1.0};  // (the frame at the press: a local rotation turns the node's axes as it goes)
  glm::vec3 startRotation{0.0f};
  float startScale = 1;

  static constexpr double kHandlePixels = 10;

  void choose(const KeyInput& keys) {
    if (keys.hit("1")) mode = Mode::move;
    if (keys.hit("2")) mode = Mode::rotate;
    if (keys.hit("3")) mode = Mode::scale;
    if (keys.hit("L")) local = !local;
  }

  // Returns whether the scene changed.
  bool update(SceneEditor& editor, const Camera& camera, int w, int h, bool mouseFree) {
    Scene& scene = editor.editing();
    ImGuiIO& io = ImGui::GetIO();
    glm::dvec2 mouse(io.MousePos.x, io.MousePos.y);
    SdfNode* node = editor.node(editor.selection);
    if (node) {
      ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x - 10, 10), ImGuiCond_Always, ImVec2(1, 0));
      ImGui::Begin("Gizmo", nullptr, ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize);
      int m = int(mode);
      ImGui::RadioButton("move (1)", &m, 0);
      ImGui::SameLine();
      ImGui::RadioButton("rotate (2)", &m, 1);
      ImGui::SameLine();
      ImGui::RadioButton("scale (3)", &m, 2);
      ImGui::SameLine();
      ImGui::Checkbox("local axes (L)", &local);
      mode = Mode(m);
      ImGui::End();
    }
    glm::dvec3 o = node ? nodeWorldOrigin(scene, editor.selection) : glm::dvec3(0.0);
    glm::dmat3 axes = handle >= 0 ? startAxes : node && local ? nodeWorldAxes(scene, editor.selection) : glm::dmat3(1.0);
    double depth = 0;
    glm::dvec2 centre = projectToView(camera, w, h, o, &depth);
    double length = 0.15 * glm::length(o - camera.position);
    glm::dvec2 handles[6];
    bool shown = node && depth > camera.near;
    if (shown) {
      ImDrawList* draw = ImGui::GetForegroundDrawList();
      const ImU32 colours[3] = {IM_COL32(230, 60, 60, 255), IM_COL32(60, 210, 60, 255), IM_COL32(70, 110, 240, 255)};
      auto at = [](glm::dvec2 p) { return ImVec2(float(p.x), float(p.y)); };
      for (int i = 0; i < 3; ++i) {
        float width = handle == i ? 4.0f : 2.5f;
        if (mode == Mode::rotate) {
          std::vector<glm::dvec2> ring = ringOutline(camera, w, h, o, axes[i], length);
          std::vector<ImVec2> points;
          for (glm::dvec2 p : ring) points.push_back(at(p));
          draw->AddPolyline(points.data(), int(points.size()), colours[i], 0, width);
          continue;
        }
        handles[i] = projectToView(camera, w, h, o + axes[i] * length);
        draw->AddLine(at(centre), at(handles[i]), colours[i], width);
        if (mode == Mode::scale) draw->AddRectFilled(at(handles[i] - 5.0), at(handles[i] + 5.0), colours[i]);
        else draw->AddCircleFilled(at(handles[i]), float(kHandlePixels * 0.6), colours[i]);
        // The plane normal to axis i: a square between the other two.
        handles[3 + i] = projectToView(camera, w, h, o + (axes[(i + 1) % 3] + axes[(i + 2) % 3]) * (0.35 * length));
        if (mode == Mode::move) draw->AddRectFilled(at(handles[3 + i] - 5.0), at(handles[3 + i] + 5.0), colours[i] & 0xA0FFFFFF);
      }
    }
    if (handle >= 0) {
      if (!ImGui::IsMouseDown(ImGuiMouseButton_Left) || !node) {
        handle = -1;
        return false;
      }
      glm::dvec3 p0 = node->position;
      glm::vec3 r0 = node->rotationDeg;
      float s0 = node->scale;
      if (mode == Mode::move && handle < 3) {
        double d = axisDragDistance(camera, w, h, origin, axes[handle], start, mouse);
        node->position = startPosition + worldDeltaInParent(scene, editor.selection, axes[handle] * d);
      } else if (mode == Mode::move) {
        glm::dvec3 d = planeDragDelta(camera, w, h, origin, axes[handle - 3], start, mouse);
        node->position = startPosition + worldDeltaInParent(scene, editor.selection, d);
      } else if (mode == Mode::rotate) {
        double angle = ringDragAngle(camera, w, h, origin, axes[handle], start, mouse);
        node->rotationDeg = rotatedDegrees(scene, editor.selection, axes[handle], angle, startRotation);
      } else {
        node->scale = float(std::clamp(startScale * scaleDragFactor(camera, w, h, origin, start, mouse), 0.01, 1000.0));
      }
      return node->position != p0 || node->rotationDeg != r0 || node->scale != s0;
    }
    if (!mouseFree || !ImGui::IsMouseClicked(ImGuiMouseButton_Left)) return false;
    // The handle nearest the press, within reach.
    int nearest = -1;
    double reach = kHandlePixels;
    for (int i = 0; shown && i < (mode == Mode::move ? 6 : 3); ++i) {
      double d = mode == Mode::rotate ? ringDistancePixels(camera, w, h, o, axes[i], length, mouse)
                                      : glm::length(handles[i] - mouse);
      if (d <= reach) reach = d, nearest = i;
    }
    if (nearest >= 0) {
      handle = nearest, start = mouse, origin = o, startAxes = axes;
      startPosition = node->position, startRotation = node->rotationDeg, startScale = node->scale;
      return false;
    }
    auto picked = pickNode(scene, w, h, mouse);
    editor.selection = picked ? *picked : NodePath{};
    return false;
  }
};

}  // namespace

int runDemoWindow(DemoRun& run, const DemoOptions& options) {
  Scene& scene = run.scene;
  const std::string& scenePath = options.scenePath;
  if (!glfwInit()) return reportError(Error{"", "", "cannot open a window (glfwInit failed); try --headless"}, kExitFailure);
  glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
  GLFWwindow* window = glfwCreateWindow(1280, 720, "hybrid", nullptr, nullptr);
  if (!window) {
    glfwTerminate();
    return reportError(Error{"", "", "cannot create a window; try --headless"}, kExitFailure);
  }
  auto ctxResult = createContext(true);
  if (!ctxResult) return reportError(ctxResult.error(), kExitFailure);
  Context& ctx = **ctxResult;
  Swapchain sc;
  VK_CHECK(glfwCreateWindowSurface(ctx.instance, window, nullptr, &sc.surface));
  createSwapchain(ctx, sc, {1280, 720});
  if (!options.windowOut.empty() && !sc.readable)
    return reportError(Error{options.windowOut, "", "cannot be written: this window's images cannot be copied from"}, kExitFailure);

  float renderScale = 0.5f, currentScale = renderScale;  // lavapipe: a quarter of the pixels by default
  auto frameResult = Frame::create(ctx, scaled(sc.extent, renderScale));
  if (!frameResult) return reportError(frameResult.error(), kExitFailure);
  std::unique_ptr<Frame> frame = std::move(*frameResult);
  // The first frames draw the scene's sky while its mesh distance fields bake on a worker (with a
  // progress bar); then the scene itself is requested, its fields found in the cache.
  Scene sky;
  sky.path = scene.path, sky.camera = scene.camera, sky.sky = scene.sky, sky.settings = scene.settings;
  if (Status e = frame->setScene(sky, false)) return reportError(*e);  // live: edits need no new shader
  struct Bake {
    std::future<Status> done;
    std::shared_ptr<std::atomic<float>> progress;
  };
  std::optional<Bake> bake;
  auto startBake = [&](const Scene& s) {
    auto progress = std::make_shared<std::atomic<float>>(0.0f);
    bake = Bake{std::async(std::launch::async,
                           [s, progress] { return prebakeMeshFields(s, [progress](float f) { *progress = f; }); }),
                progress};
  };
  startBake(scene);

  UiPass ui;
  ui.renderPass = createUiRenderPass(ctx, sc.format);
  createFramebuffers(ctx, ui, sc);
  ui.pool = createDescriptorPool(ctx, {{0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER}}, 16);
  createUpscale(ctx, ui);
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;
  ImGui_ImplGlfw_InitForVulkan(window, true);
  ImGui_ImplVulkan_InitInfo ii{};
  ii.Instance = ctx.instance;
  ii.PhysicalDevice = ctx.physical;
  ii.Device = ctx.device;
  ii.QueueFamily = ctx.queueFamily;
  ii.Queue = ctx.queue;
  ii.DescriptorPool = ui.pool;
  ii.MinImageCount = sc.minImageCount;
  ii.ImageCount = uint32_t(sc.images.size());
  ii.MSAASamples = VK_SAMPLE_COUNT_1_BIT;
  ii.CheckVkResultFn = checkVk;
  ImGui_ImplVulkan_Init(&ii, ui.renderPass);
  ctx.submitNow([](VkCommandBuffer cmd) { ImGui_ImplVulkan_CreateFontsTexture(cmd); });
  ImGui_ImplVulkan_DestroyFontUploadObjects();

  VkCommandBuffer cmd;
  VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  ai.commandPool = ctx.commandPool;
  ai.commandBufferCount = 1;
  VK_CHECK(vkAllocateCommandBuffers(ctx.device, &ai, &cmd));
  VkFenceCreateInfo fci{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  fci.flags = VK_FENCE_CREATE_SIGNALED_BIT;
  VkFence fence;
  VK_CHECK(vkCreateFence(ctx.device, &fci, nullptr, &fence));
  VkSemaphoreCreateInfo sci{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
  VkSemaphore acquired;
  VK_CHECK(vkCreateSemaphore(ctx.device, &sci, nullptr, &acquired));
  std::vector<VkSemaphore> rendered(sc.images.size());  // one per image: presentation holds it
  for (VkSemaphore& s : rendered) VK_CHECK(vkCreateSemaphore(ctx.device, &sci, nullptr, &s));

  FlyCamera camera(run.game() ? run.game()->camera() : scene.camera);
  bool playing = run.game() != nullptr, help = false, sceneEdited = false;
  KeyInput lastKeys;
  int frameIndex = 0;
  SceneEditor editor(scene);
  Gizmo gizmo;
  bool commitPending = false;
  std::optional<glm::dvec2> scriptMouse;  // the script's mouse, once it has moved it
  bool scriptButtons[3] = {false, false, false};
  auto fileTime = [&] {
    std::error_code ec;
    auto t = std::filesystem::last_write_time(scenePath, ec);
    return ec ? std::filesystem::file_time_type{} : t;
  };
  auto lastFileTime = fileTime();
  std::unique_ptr<Frame> referenceFrame;  // made when P asks for the reference
  DemoStats stats;
  Buffer shown;  // (--window-out: the last frame as the window showed it)
  VkExtent2D shownExtent{};
  std::string error;
  bool resize = false, firstFrame = true, measuring = false, act0Edited = false;
  auto last = std::chrono::steady_clock::now(), changeStart = last, lastEdit = last;
  while (!glfwWindowShouldClose(window) && (options.frames == 0 || frameIndex < options.frames)) {
    glfwPollEvents();
    nlohmann::json logExtra;  // (the window's size and the frame's; P's comparison, the frame it ran)
    auto now = std::chrono::steady_clock::now();
    double dt = std::chrono::duration<double>(now - last).count();
    last = now;
    stats.frameMs = dt * 1000;
    if (measuring) stats.longestFrameDuringMs = std::max(stats.longestFrameDuringMs, stats.frameMs);

    int fw, fh;
    glfwGetFramebufferSize(window, &fw, &fh);
    if (fw == 0 || fh == 0) {  // minimised
      glfwWaitEvents();
      continue;
    }
    VK_CHECK(vkWaitForFences(ctx.device, 1, &fence, VK_TRUE, UINT64_MAX));
    if (!firstFrame) stats.passMs = frame->passTimes();
    if (resize || uint32_t(fw) != sc.extent.width || uint32_t(fh) != sc.extent.height) {
      vkDeviceWaitIdle(ctx.device);
      createSwapchain(ctx, sc, {uint32_t(fw), uint32_t(fh)});
      createFramebuffers(ctx, ui, sc);
      frame->resize(scaled(sc.extent, renderScale));
      resize = false;
    }
    if (currentScale != renderScale) frame->resize(scaled(sc.extent, currentScale = renderScale));
    stats.renderSize = frame->targets().extent;

    ImGui_ImplVulkan_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    if (scriptMouse) {  // (this ImGui reads the mouse's state, not events: set after the backend's)
      ImGui::GetIO().MousePos = ImVec2(float(scriptMouse->x), float(scriptMouse->y));
      for (int b = 0; b < 3; ++b) ImGui::GetIO().MouseDown[b] = scriptButtons[b];
    }
    ImGui::NewFrame();
    ImGuiIO& io = ImGui::GetIO();
    KeyInput keys = windowKeys(window, lastKeys, !io.WantCaptureKeyboard);
    lastKeys = keys;
    KeyInput all = run.advance(frameIndex, options.fixedDt > 0 ? options.fixedDt : dt, playing ? &keys : nullptr, playing);
    all.down.insert(keys.down.begin(), keys.down.end());  // (in edit mode the game sees no window keys)
    all.pressed.insert(keys.pressed.begin(), keys.pressed.end());
    // A script's resize: the window asks for it, and the swapchain follows when it has its new size.
    if (run.resize()) glfwSetWindowSize(window, int(run.resize()->width), int(run.resize()->height));
    for (const MouseEvent& m : run.mouse()) {  // a script's mouse: given to ImGui from the next frame on
      scriptMouse = glm::dvec2(m.x, m.y);
      int button = m.button == "right" ? 1 : m.button == "middle" ? 2 : 0;
      if (m.action != "move") scriptButtons[button] = m.action == "press";
    }
    // Tab: play <-> edit. Back in play after edits, the game starts again in the edited world.
    if (all.hit("TAB") && run.game()) {
      playing = !playing;
      if (playing && sceneEdited) {
        if (Status e = run.restartGame()) error = e->message(), playing = false;
        sceneEdited = false;
      }
      if (!playing) camera = FlyCamera(run.game()->camera()), act0Edited = true;
    }
    if (all.hit("F1")) help = !help;
    bool moved = !playing && camera.update(window, dt, !io.WantCaptureKeyboard, !io.WantCaptureMouse);
    DemoActions act;
    if (playing) {
      drawGameHud(*run.game(), stats, stats.configuration, help, error);
      // The right mouse turns the camera about the marble, as Q/E do.
      if (!io.WantCaptureMouse && ImGui::IsMouseDown(ImGuiMouseButton_Right)) run.game()->turn(io.MouseDelta.x * 0.006);
    }
    else {
      // The editor: its panels, the viewport's click and gizmo, and the keys; every edit is an
      // undo step (a drag: one, when the mouse is let go). Camera moves are not steps.
      editor.editing() = scene;
      act = drawDemoUi(editor, scenePath, stats, error, renderScale);
      if (!io.WantTextInput) gizmo.choose(all);
      act.edited |= gizmo.update(editor, scene.camera, int(io.DisplaySize.x), int(io.DisplaySize.y), !io.WantCaptureMouse);
      bool ctrl = all.held("CTRL") || io.KeyCtrl, typing = io.WantTextInput;
      if (!typing) {
        act.undo |= ctrl && all.hit("Z");
        act.redo |= ctrl && all.hit("Y");
        act.duplicate |= ctrl && all.hit("D");
        act.remove |= all.hit("DELETE");
        act.save |= ctrl && all.hit("S");
        if (all.hit("N") && !ctrl) {  // a sphere 3 m ahead (and selected)
          editor.add(NodeKind::sphere, {}, scene.camera.position + glm::normalize(scene.camera.target - scene.camera.position) * 3.0);
          act.edited = true;
        }
      }
      if (act.edited) commitPending = true;
      if (commitPending && !ImGui::IsMouseDown(ImGuiMouseButton_Left)) editor.commit(), commitPending = false;
      Camera view = scene.camera;
      if (act.undo && editor.undo()) act.edited = true;
      if (act.redo && editor.redo()) act.edited = true;
      if (act.duplicate && !editor.duplicate(editor.selection).empty()) act.edited = true;
      if (act.remove && editor.remove(editor.selection)) act.edited = true;
      editor.editing().camera = view;  // (an undo keeps the view)
      scene = editor.scene();
      // The file changed on disk (another editor, a script): read again, as one undoable step.
      if (frameIndex % 15 == 0 && fileTime() != lastFileTime) {
        lastFileTime = fileTime();
        auto loaded = loadScene(scenePath);
        if (!loaded) error = loaded.error().message();
        else {
          defaultQuality(loaded->settings, "interactive");
          loaded->camera = view;
          editor.replace(*loaded);
          scene = editor.scene();
          act.edited = true;
        }
      }
    }
    if (act0Edited) act.edited = true, act0Edited = false;
    if (act.edited) sceneEdited = true;
    if (bake) {
      ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x * 0.5f, io.DisplaySize.y * 0.5f), ImGuiCond_Always, ImVec2(0.5f, 0.5f));
      ImGui::Begin("Baking", nullptr, ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize);
      ImGui::Text("Baking the meshes' distance fields");
      ImGui::ProgressBar(bake->progress->load(), ImVec2(320, 0));
      ImGui::End();
    }
    ImGui::Render();
    if (moved) scene.camera = camera.camera();
    // M: the SDF layer's primary visibility, marched or splatted (a structural change: compiled on
    // the worker while the current mode keeps drawing).
    if (act.switchMode || (!playing && keys.hit("M"))) {
      scene.settings.mode = scene.settings.mode == "splat" ? "march" : "splat";
      act.edited = true;
    }
    if (act.reload || (!io.WantCaptureKeyboard && ImGui::IsKeyPressed(GLFW_KEY_F5))) {
      auto loaded = loadScene(scenePath);
      if (!loaded) error = loaded.error().message();  // the last good scene keeps drawing
      else {
        scene = *loaded, camera = FlyCamera(scene.camera), startBake(scene);
        defaultQuality(scene.settings, "interactive");
      }
    }
    if (bake && bake->done.wait_for(std::chrono::seconds(0)) == std::future_status::ready) {
      bake->done.get();  // its errors are the scene's, which requesting it reports
      bake.reset();
      act.edited = true;
    }
    if (act.save) {  // (readable JSON, whole or not at all)
      editor.editing() = scene;
      Status e = editor.save(scenePath);
      error = e ? e->message() : "";
      lastFileTime = fileTime();
    }
    Scene drawn = playing ? run.sceneToDraw() : scene;
    if (playing && !bake) {  // the game's frame: its values when they changed, else its camera
      if (run.valuesChanged(drawn)) act.edited = true;
      else frame->setCamera(drawn.camera);
    }
    if (act.edited && !bake) {  // (edits while a bake runs are requested when it is done)
      bool wasCompiling = frame->compiling();
      if (!playing) drawn.camera = camera.camera();
      if (Status e = frame->requestScene(drawn)) error = e->message();
      else error.clear();
      if (!frame->lastRequestMovedOnlyDynamicNodes()) lastEdit = now;  // (the game's frames settle)
      if (frame->compiling() && !wasCompiling) {  // a structural change: time it
        changeStart = now;
        measuring = true;
        stats.longestFrameDuringMs = 0;
      }
    }
    if (auto e = frame->poll()) error = e->message();
    // P: the reference configuration renders this camera once, and the last frame is measured
    // against it (display-referred). It blocks for its compile and frame.
    if (act.compareWithReference || (!io.WantCaptureKeyboard && all.hit("P"))) {
      vkDeviceWaitIdle(ctx.device);
      Scene reference = frame->scene();
      makeReference(reference.settings);
      if (!referenceFrame || referenceFrame->targets().extent.width != frame->targets().extent.width ||
          referenceFrame->targets().extent.height != frame->targets().extent.height) {
        auto made = Frame::create(ctx, frame->targets().extent);
        if (made) referenceFrame = std::move(*made);
      }
      if (referenceFrame) {
        if (Status e = referenceFrame->setScene(reference)) {
          error = e->message();
        } else {
          referenceFrame->renderOnce();
          DisplayError d = displayError(referenceFrame->readback().color, frame->readback().color);
          stats.referencePsnrDb = d.psnrDb, stats.referenceRmse = d.rmse;
          logExtra["reference_psnr_db"] = std::round(std::min(d.psnrDb, 99.0) * 100) / 100;
          logExtra["reference_rmse_srgb"] = std::round(d.rmse * 1e5) / 1e5;
          stats.referenceMs = 0;
          for (auto& [name, ms] : referenceFrame->passTimes()) stats.referenceMs += ms;
        }
      }
    }
    {
      Sampling s = frame->sampling();
      char text[200];
      const RenderSettings& rs = frame->scene().settings;
      int n = std::snprintf(text, sizeof text, "%s: render scale %g, temporal reuse %s, cone prepass %s; mode %s",
                            rs.quality.c_str(), 1.0 / s.stride, s.temporal ? "on" : "off", s.conePrepass ? "on" : "off",
                            rs.mode.c_str());
      if (rs.mode == "splat" && n > 0 && n < int(sizeof text))
        std::snprintf(text + n, sizeof text - n, " (%zu points)", frame->splatPoints());
      stats.configuration = text;
    }
    if (measuring && !frame->compiling()) {
      stats.lastSwapMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - changeStart).count();
      stats.lastCompileMs = frame->lastCompileMs();
      measuring = false;
    }
    // Edits settled: compile the values in as constants (several times faster on lavapipe).
    if (now - lastEdit > std::chrono::milliseconds(500)) frame->settle();
    stats.compiling = measuring;
    stats.baked = frame->drawingBaked();
    if (moved) frame->setCamera(camera.camera());

    uint32_t index;
    VkResult r = vkAcquireNextImageKHR(ctx.device, sc.swapchain, UINT64_MAX, acquired, VK_NULL_HANDLE, &index);
    if (r == VK_ERROR_OUT_OF_DATE_KHR) {
      resize = true;
      continue;
    }
    VK_CHECK(r);
    VK_CHECK(vkResetFences(ctx.device, 1, &fence));
    VK_CHECK(vkResetCommandBuffer(cmd, 0));
    VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    VK_CHECK(vkBeginCommandBuffer(cmd, &bi));
    frame->record(cmd);
    VkRenderPassBeginInfo rpb{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
    rpb.renderPass = ui.renderPass;
    rpb.framebuffer = ui.framebuffers[index];
    rpb.renderArea = {{0, 0}, sc.extent};
    vkCmdBeginRenderPass(cmd, &rpb, VK_SUBPASS_CONTENTS_INLINE);
    drawUpscale(ctx, cmd, ui, frame->targets().ldr, sc.extent);
    ImGui_ImplVulkan_RenderDrawData(ImGui::GetDrawData(), cmd);
    vkCmdEndRenderPass(cmd);
    bool lastFrame = options.frames > 0 && frameIndex == options.frames - 1;
    if (lastFrame && !options.windowOut.empty()) {
      destroyBuffer(ctx, shown);
      shown = createBuffer(ctx, VkDeviceSize(sc.extent.width) * sc.extent.height * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true);
      shownExtent = sc.extent;
      copyShownImage(cmd, sc.images[index], sc.extent, shown);
    }
    VK_CHECK(vkEndCommandBuffer(cmd));
    VkPipelineStageFlags waitStage = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    si.waitSemaphoreCount = 1;
    si.pWaitSemaphores = &acquired;
    si.pWaitDstStageMask = &waitStage;
    si.commandBufferCount = 1;
    si.pCommandBuffers = &cmd;
    si.signalSemaphoreCount = 1;
    si.pSignalSemaphores = &rendered[index];
    VK_CHECK(vkQueueSubmit(ctx.queue, 1, &si, fence));
    VkPresentInfoKHR pi{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
    pi.waitSemaphoreCount = 1;
    pi.pWaitSemaphores = &rendered[index];
    pi.swapchainCount = 1;
    pi.pSwapchains = &sc.swapchain;
    pi.pImageIndices = &index;
    r = vkQueuePresentKHR(ctx.queue, &pi);
    if (r == VK_ERROR_OUT_OF_DATE_KHR || r == VK_SUBOPTIMAL_KHR) resize = true;
    else VK_CHECK(r);
    firstFrame = false;
    logExtra["window"] = {sc.extent.width, sc.extent.height};
    logExtra["render_size"] = {frame->targets().extent.width, frame->targets().extent.height};
    run.logFrame(frameIndex, stats.frameMs, logExtra);
    ++frameIndex;
  }
  if (Status e = run.finish()) reportError(*e, kExitFailure);
  if (options.outGiven) {  // the last frame drawn (scripted runs of the window)
    vkDeviceWaitIdle(ctx.device);
    if (Status e = writePng(options.out, frame->readback().color)) reportError(*e, kExitFailure);
  }
  if (shown.buffer) {
    vkDeviceWaitIdle(ctx.device);
    if (Status e = writePng(options.windowOut, shownImage(shown, shownExtent, sc.format))) reportError(*e, kExitFailure);
    destroyBuffer(ctx, shown);
  }

  vkDeviceWaitIdle(ctx.device);
  ImGui_ImplVulkan_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  frame.reset();
  for (VkSemaphore s : rendered) vkDestroySemaphore(ctx.device, s, nullptr);
  vkDestroySemaphore(ctx.device, acquired, nullptr);
  vkDestroyFence(ctx.device, fence, nullptr);
  for (VkFramebuffer f : ui.framebuffers) vkDestroyFramebuffer(ctx.device, f, nullptr);
  vkDestroyPipeline(ctx.device, ui.upscale, nullptr);
  destroyPipelineLayout(ctx, ui.upscaleLayout);
  vkDestroySampler(ctx.device, ui.linear, nullptr);
  vkDestroyRenderPass(ctx.device, ui.renderPass, nullptr);
  vkDestroyDescriptorPool(ctx.device, ui.pool, nullptr);
  destroySwapchainImages(ctx, sc);
  vkDestroySurfaceKHR(ctx.instance, sc.surface, nullptr);
  glfwDestroyWindow(window);
  glfwTerminate();
  return Context::validationMessages > 0 ? kExitFailure : kExitOk;
}

}  // namespace hybrid

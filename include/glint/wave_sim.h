// glint/wave_sim.h: height-field water on the GPU, read by the engine's vertex stage.
//
// WaveSim integrates the 2D wave equation with the Verlet rule v = ((h - h_prev) + k L) * d,
// h_new = h + v (L the 5-point Laplacian, k = (c dt / dx)^2, the damping d applied to the velocity after
// the acceleration) in compute shaders over two R32F storage images, h and h_prev, where each step's
// h_new overwrites h_prev. After the steps of a frame it publishes the surface into one RGBA16F texture
// that stays the same VkImage, view and sampler for the object's whole life, so the engine binds it
// once. Nothing is read back to the host in the frame loop. The CPU reference of every rule here is
// glint/reference/wave.h; grid and coordinate conventions are in glint/wave_types.h.
//
// Frame loop (frames in flight = F, WaveSimDesc::framesInFlight):
//   sim.addDrop({...});                  // any time: queued on the host
//   sim.setBody(0, boatPose);            // any time: the pose this frame
//   uint32_t steps = sim.record(cmd, frameSeconds);  // before the render pass that samples the surface
//   ... draw the water plane with sim.surface().view / sampler in the vertex stage ...
// Every record() (and recordSteps()) is one frame: it uses per-frame slot (frame index % F), so the
// engine must have waited for the command buffer of the record F calls earlier before calling it
// again, as it does for its own per-frame resources. All command buffers run on one queue (or the
// engine orders them with semaphores). Each command buffer a record() went into must be submitted, once
// and in record order: the WaveSim advances its own state (the slot, the step accumulator, the first
// record's clears, the images' states) when it records, not when the GPU runs the work. A frame the
// engine abandons after recording (a swapchain out of date) is still submitted, or the WaveSim is made
// again.
//
// What record() does, in order, all in the engine's command buffer and outside a render pass:
//   1. the first time: clears the height images (two, four with blocking), the cell-factor image, the
//      obstacle mask (unless recordObstacleCopy has filled it) and the blend image, and zeroes the
//      non-finite counter;
//   2. uploads what setState() and setObstacles() queued;
//   3. lands the disturbances (one dispatch over the rectangle they touch, or the whole grid when the
//      blend image or a new mask is involved): queued drops, moved bodies, the blend image (added, then
//      cleared); obstacle cells are held at 0. A new mask (and the first record) also bakes the cell
//      factors the steps read (sponge factor, obstacle mark). With a limit of 2 (or the tiles, 2..4) and
//      steps to run, drops and bodies alone need no dispatch of their own: the first step dispatch lands
//      them;
//   4. runs the steps with a compute-to-compute barrier between dispatches, whatever the boundary modes
//      (an absorbing edge cell is computed by its inward neighbour): one dispatch per step when the
//      resolved limit, substepsPerDispatch(), is 1 (automatic, 0, resolves to 1 today), else
//      ceil(steps / limit) blocked dispatches;
//   5. publishes the surface (when anything changed) and leaves it in WaveSimDesc::publishedState; with
//      a limit of 2 (or the tiles) the last step dispatch does it (the surface is in GENERAL during the
//      step dispatches);
//   6. copies the non-finite counter into this frame's slot of a host-visible ring.
// The seed's frame (two steps, a moving body, drops) is one dispatch with a limit of 2 (or the tiles),
// four without blocking. The register strips' deeper builds (limits 3..8) leave the landing and the
// publish to their passes: on lavapipe the code for them made every step dispatch take about 1.5 times
// as long, where the publish pass costs about two to three one-step dispatches (README, Performance).
// It leaves the compute bind point to the engine to rebind: the pipeline, the push constants and every
// descriptor set (glint binds its set 0 with its own pipeline layout, which disturbs the sets bound with
// an incompatible one). Graphics state is untouched.
//
// Published encoding, chosen so that one bilinear fetch in the vertex stage gives everything:
//   r = h, g = dh/dx, b = dh/dy (height units per CELL, central differences), a = h - h_prev.
// Slopes rather than a normal because slopes filter linearly (a bilinear fetch of slopes is the slope
// of the filtered surface, where filtered normals shorten and must be renormalized), and because a
// normal depends on the world scale and the height scale the engine draws with, which the simulation
// does not know: glint/water_surface.glsl (shaders/include, installed) turns slopes into the normal
// for the engine's scale in one normalize. RGBA16F is the one float format whose storage, linear
// filtering and blending are all guaranteed; fp16 keeps about 3 significant digits of each value.
#pragma once

#include <glint/context.h>
#include <glint/image_state.h>
#include <glint/status.h>
#include <glint/wave_types.h>

#include <cstdint>
#include <memory>
#include <span>

namespace glint {

// The blocked step's kernel (WaveSimDesc::substepsPerDispatch 2..8, the tiles 2..4). Both give the
// one-step path's results bit for bit (on a GPU, registerStrips only where the driver evaluates a fused multiply-add as
// a multiply and an add, as lavapipe does: see below); they differ in where the cells live between
// substeps. Figures: README,
// Performance (lavapipe timed with glint-bench; RADV's NAVI21 compiled through Mesa's null device,
// RADV_FORCE_FAMILY, which runs nothing).
enum class WaveBlockedKernel : uint32_t {
  // registerStrips on a CPU device (VK_PHYSICAL_DEVICE_TYPE_CPU, such as lavapipe); sharedTiles on any
  // other device that has the 21168 bytes of compute shared memory the tiles take, for a limit of at
  // most 4; else registerStrips.
  automatic = 0,
  // Each invocation advances a strip of 16 columns and 64 to 256 rows (WaveSimDesc::stripRows) in
  // registers, loading it once with a halo of one cell more than the steps its build can take on each
  // side (builds of 2, 4 and 8 levels: the fewest that cover the limit). Made for CPU devices: on
  // lavapipe, from 512^2 up, in the fastest state of 2026-12-21, it runs at 2.1-3.0 times the bare
  // stencil at 4 steps a dispatch and 2.8-3.8 at 8 (README, Performance; before the deeper builds left
  // the landing and publish to their passes, 1.0-2.8 at 4 steps, and at 8 steps 1.5-2.7 in fast states
  // and 1.7-4.4 in slow ones); its
  // WaveSim creates in about 43 ms with 4 levels and 110 ms with 8 (Mesa's cache off). On a GPU its windows (several hundred floats an invocation) spill: for NAVI21
  // the four-level build takes all 256 VGPRs and 1446 scratch accesses.
  // Its arithmetic loses `precise` in spirv-opt's loop unrolling (SPIRV-Tools 2023.1 drops decorations
  // from unrolled copies), after which spirv-opt fuses some multiplies into adds (GLSL.std.450 Fma).
  registerStrips = 1,
  // Each 16 x 16 workgroup advances a 32 x 32 tile in shared memory (21168 bytes) by up to 4 steps,
  // loaded with a halo of up to 5 cells: the usual GPU form, 17 VGPRs and no scratch for NAVI21 (as the
  // one-step pass), and quick to create. On lavapipe, where each shared-memory access is a loop over the lanes, it
  // runs at 0.15-0.23 of the bare stencil. GPU speed is unmeasured.
  sharedTiles = 2,
};

// The largest WaveSimDesc::substepsPerDispatch: the register strips' largest build, and the tiles'.
inline constexpr uint32_t kWaveMaxSubstepsPerDispatch = 8;
inline constexpr uint32_t kWaveTilesMaxSubstepsPerDispatch = 4;

struct WaveSimDesc {
  // Grid size in cells, each from 2 to the device's maxImageDimension2D; any size, not only squares
  // or powers of two.
  uint32_t width = 128;
  uint32_t height = 128;

  // Physics. Either k directly (courantSquared > 0: k = (c dt / dx)^2 per step, 0 < k <= 1/2), or
  // derived from waveSpeed, cellSize and stepRate (courantSquared = 0). k above 1/2 is unstable and an
  // error (unless raiseStepRateForStability), and the message says what the largest allowed values are.
  float courantSquared = 0.0f;
  float cellSize = 0.05f;        // metres per cell (dx), > 0
  float waveSpeed = 1.0f;        // metres per second (c), >= 0
  float dampingPerSecond = 0.0f; // gamma >= 0: each step multiplies the velocity by exp(-gamma dt)

  // Time: steps run at a fixed rate from an accumulator of frame time, at most maxStepsPerFrame per
  // record() (the rest of a long frame is dropped, so a hitch slows the water instead of spiralling;
  // the context's message callback hears about it once).
  float stepRate = 60.0f;          // steps per second (dt = 1 / stepRate), > 0
  uint32_t maxStepsPerFrame = 8;   // 1..1024
  // When k derived from physics exceeds 1/2: multiply stepRate by the smallest integer that brings
  // k to at most 0.49 (kSafeCourantSquared) instead of failing. WaveSim::stepRate() tells the result.
  bool raiseStepRateForStability = false;

  // Boundaries, per edge. Periodic must be set on both edges of an axis; absorbing needs >= 3 cells
  // across its axis; sponge bands (spongeWidth cells) must fit in the grid.
  WaveEdges edges;
  // A band wide against the longest waves absorbs best: a 24-cell band at strength 0.2 returns 1.5%
  // of a pulse 6 cells wide, a 16-cell band about 4%, an 8-cell band about 8%.
  uint32_t spongeWidth = 16;       // >= 1
  float spongeStrength = 0.2f;     // (0, 1]: sigma at the outermost cell is 1 - spongeStrength

  // Disturbances queued per frame.
  uint32_t maxDropsPerFrame = 64;  // 0..65536: addDrop fails beyond this many before a record
  uint32_t maxBodies = 4;          // 0..256 body slots for setBody
  // The blending path: VK_FORMAT_UNDEFINED (none), VK_FORMAT_R16_SFLOAT or VK_FORMAT_R16G16B16A16_SFLOAT.
  // See blendTarget().
  VkFormat blendFormat = VK_FORMAT_UNDEFINED;

  // The state record() leaves the published surface in: the layout and the stages and accesses of
  // the engine's reads of it. The layout must be SHADER_READ_ONLY_OPTIMAL, READ_ONLY_OPTIMAL or GENERAL,
  // and neither the stages nor the accesses may be empty.
  ImageState publishedState = kSampledByVertexAndFragment;
  // Per-frame host data (drops, bodies, uploads, the counter read-back) is ringed over this many
  // frames: 1..8.
  uint32_t framesInFlight = 2;

  // Temporal blocking: how many steps one dispatch may advance. 0 (automatic): currently 1 on every
  // device: on lavapipe the register strips are slow to create (35-110 ms, against 11-13 ms for all of
  // the one-step path's pipelines), which an engine should choose to pay, and the tiles are slow to
  // run; GPUs are unmeasured. 1: one dispatch per step (two height images).
  // 2..8 (2..4 with the shared tiles): the blocked step (blockedKernel) advances the grid that many
  // steps a dispatch and writes it to a second pair of height images (two more R32F images, 8 bytes per
  // cell; the pair stateImages() names alternates). With the register strips on lavapipe, from 512^2
  // up, that is 2.1-3.0 times the bare stencil's cells per second at 4 steps a dispatch and 2.8-3.8 at 8
  // in the fastest state measured (glint-bench; the ratio moves with the machine's state), against
  // 1.2-1.5 for the one-step path. A strip dispatch costs about the same for any step count up to its
  // build's levels (2, 4 or 8), so those limits pay best, and 8 best of all for large grids, at about
  // 2.5 times the four-level build's time to create. With a limit of 2 (or the tiles) the step dispatches
  // also land drops and bodies and publish (record(), above); the deeper strips leave that to the
  // disturbance and publish passes, which cost them less than carrying that code. One dispatch a frame
  // also keeps a small grid's frame short on lavapipe, where each dispatch after a long draw starts
  // cold. GPUs are unmeasured.
  // Every boundary mode, obstacles, damping and disturbances work either way, and the results are the
  // same bit for bit on lavapipe (tests/test_wave_blocking.cpp: tolerance 0): each cell is computed by
  // the same operations in the same order, and cells beyond an edge are supplied by the edge rule
  // (periodic: the wrapped cells themselves). On a GPU the register strips match only to rounding
  // where the driver fuses the multiply-adds their SPIR-V carries (WaveBlockedKernel above). A record
  // of n steps takes ceil(n / limit) dispatches of nearly equal length. Only the pipelines a
  // description needs are compiled: one step pipeline with blocking; without it, one with a sponge edge
  // and two otherwise (with and without obstacles).
  uint32_t substepsPerDispatch = 0;
  // Which blocked kernel runs when substepsPerDispatch is 2..8 (unused otherwise, but still checked to
  // be one of the three values). sharedTiles with blocking on a device without 21168 bytes of compute
  // shared memory fails with ErrorCode::missingFeature, and with a limit above 4 with
  // ErrorCode::invalidArgument.
  WaveBlockedKernel blockedKernel = WaveBlockedKernel::automatic;
  // How many rows each register strip walks (used only when the strips run; still checked): 64, 128
  // or 256, or 0 (automatic). A strip computes the rows of its halo above and below it (one more than
  // its build's levels on each side) as well as its own, so taller strips compute fewer cells twice,
  // and leave fewer workgroups. Automatic, on a CPU device: 256 or 128 rows when that still gives each
  // hardware thread of the host (lavapipe's default thread count) two workgroups, else 64; on other
  // devices 64 (unmeasured). On lavapipe at 8 steps a dispatch, automatic (128 rows at 256^2 on two
  // threads, 256 above) ran 0-29% faster than 64 rows, about 17% in the median, timed in the same
  // processes (examples/bench/README.md, 2026-12-21). The results do not depend on it.
  // WaveSim::stripRows() tells what it resolved to.
  uint32_t stripRows = 0;
};

// The published surface: the same handles for the object's whole life. Its contents are defined once
// a command buffer holding the first record() has run; after each record() it is in `state`.
struct WaveSurface {
  VkImage image = VK_NULL_HANDLE;
  VkImageView view = VK_NULL_HANDLE;  // 2D, the one level
  VkSampler sampler = VK_NULL_HANDLE; // bilinear, no mips; repeats along an axis that is periodic at both
                                      // edges, clamps to the edge otherwise
  VkFormat format = VK_FORMAT_R16G16B16A16_SFLOAT;
  uint32_t width = 0, height = 0;     // the grid's size: texel (x, y) is cell (x, y)
  ImageState state;                   // WaveSimDesc::publishedState
};

// The blend image (WaveSimDesc::blendFormat): the engine draws into it with additive blending between
// frames (e.g. splashes, wakes from particles), and the next record() adds its red channel, in height
// units, into the water (as a displacement, like every disturbance) and clears it to 0. Other channels
// are ignored. Cells under obstacles discard what was drawn there.
// Hand-out: from the first record() on, the image is cleared and in `state` (COLOR_ATTACHMENT_OPTIMAL,
// last written by the COLOR_ATTACHMENT_OUTPUT stage), ready for vkCmdBeginRendering with
// loadOp = LOAD and blending ONE + ONE. Hand-back: the engine leaves it in the same layout when it
// calls record() again, its writes done in the color attachment output stage (record waits for them).
// Do not draw into it before the first record(). Usage: color attachment, storage, transfer dst.
struct WaveBlendTarget {
  VkImage image = VK_NULL_HANDLE;     // VK_NULL_HANDLE when WaveSimDesc::blendFormat is UNDEFINED
  VkImageView view = VK_NULL_HANDLE;
  VkFormat format = VK_FORMAT_UNDEFINED;
  uint32_t width = 0, height = 0;
  ImageState state;
};

// The simulation state itself, for tools and tests (e.g. glint-wave reads the final height): R32F,
// `current` holds h and `previous` h_prev. Valid until the next record(), which may swap them. After a
// record() both are in `state` (GENERAL, last touched by compute shader storage access); whoever reads
// them must leave them in that state. Never read in a frame loop: that is a GPU-to-host stall.
struct WaveStateImages {
  VkImage current = VK_NULL_HANDLE;
  VkImage previous = VK_NULL_HANDLE;
  VkFormat format = VK_FORMAT_R32_SFLOAT;
  uint32_t width = 0, height = 0;
  ImageState state;
};

// An engine image to copy the obstacle mask from (recordObstacleCopy): one-byte texels
// (VK_FORMAT_R8_UNORM, R8_UINT, R8_SNORM, R8_SINT or R8_SRGB), the grid's size, created with
// VK_IMAGE_USAGE_TRANSFER_SRC_BIT; a non-zero byte marks an obstacle. recordObstacleCopy refuses an image
// whose format, usage or size is wrong before it records anything.
struct WaveObstacleImage {
  VkImage image = VK_NULL_HANDLE;
  VkFormat format = VK_FORMAT_R8_UNORM;
  VkImageUsageFlags usage = 0;  // the usage it was created with: needs VK_IMAGE_USAGE_TRANSFER_SRC_BIT
  uint32_t width = 0, height = 0;
  uint32_t mipLevel = 0, arrayLayer = 0;
  // Its state now, and recordObstacleCopy leaves it in this state again: stages named, and accesses
  // too when the layout is not TRANSFER_SRC_OPTIMAL (moving it back is a write only they see).
  ImageState state;
};

// Optional GPU timestamps around what record() does, for the engine's profiler: record() writes
// query firstQuery at its start, firstQuery + 1 when the disturbances and steps are done (the
// simulation) and firstQuery + 2 when the surface is published (stage: all commands). Where the last
// step dispatch publishes (a limit of 2, or the tiles), both come after it: the publish counts as
// simulation. The engine owns
// the timestamp query pool and resets those three queries before the record.
struct WaveTimestamps {
  VkQueryPool pool = VK_NULL_HANDLE;
  uint32_t firstQuery = 0;
};

class WaveSim {
 public:
  // Validates the whole description (errors name the field and value; k over the bound states the
  // numbers and the largest allowed values) and the device's format support before allocating
  // anything; on any failure nothing is left allocated. Records nothing: the state is zero (flat
  // water at rest) from the first record() on.
  static Result<WaveSim> create(Context& context, const WaveSimDesc& desc);

  WaveSim(WaveSim&&) noexcept;
  WaveSim& operator=(WaveSim&&) noexcept;
  WaveSim(const WaveSim&) = delete;
  WaveSim& operator=(const WaveSim&) = delete;
  ~WaveSim();  // the engine destroys it once the GPU is done with every command buffer it recorded into

  // One frame: adds frameSeconds to the accumulator and records as many fixed steps as it holds, at
  // most maxStepsPerFrame (see the header comment for everything it records). A negative or
  // non-finite frameSeconds counts as 0. Returns the number of steps recorded (possibly 0: queued
  // disturbances still land, and the surface is published when they changed anything).
  uint32_t record(VkCommandBuffer cmd, double frameSeconds, const WaveTimestamps* timestamps = nullptr);
  // One frame of exactly `steps` steps, for tools and tests: no accumulator, no cap (a long run is
  // best split over several command buffers). Same per-frame slot rule as record().
  void recordSteps(VkCommandBuffer cmd, uint32_t steps, const WaveTimestamps* timestamps = nullptr);

  // A drop, landing at the next record(). Errors: a non-finite field, radius <= 0, a centre outside the
  // grid ([0, width] x [0, height]), or more than maxDropsPerFrame drops queued.
  Status addDrop(const WaveDrop& drop);
  // Sets the pose of body `index` (< maxBodies) for the next record(). The record after its first pose
  // presses it into the water; each record() after a pose change lands the volume-conserving
  // displacement of the move (see WaveBody).
  // Errors: an index out of range, a non-finite field, half sizes <= 0, a centre outside the grid.
  Status setBody(uint32_t index, const WaveBody& body);
  // Lifts the body out at the next record() (its footprint's volume comes back); the water keeps the
  // waves it made.
  Status removeBody(uint32_t index);

  // Replaces the whole state at the next record() (previousHeight empty: at rest, h_prev = h).
  // width * height values each, row-major, finite. Host memory for the upload (F slots of 8 bytes a
  // cell) is allocated at the first call; it may fail with outOfMemory, or with invalidArgument when
  // that ring would be larger than the device's maxBufferSize (the message says so).
  Status setState(std::span<const float> height, std::span<const float> previousHeight = {});

  // The obstacle mask (rocks, shore): width * height bytes, row-major, non-zero = obstacle. Obstacle
  // cells are held at 0 from the next record() on; the water around them sees a fixed wall. Like
  // setState, allocates its upload ring at the first call.
  Status setObstacles(std::span<const uint8_t> mask);
  void clearObstacles();  // from the next record() on
  // Records a copy of the mask from an engine image into `cmd` now (outside a render pass); it takes
  // effect at the next record(), which must come later in submission order. Clobbers nothing.
  Status recordObstacleCopy(VkCommandBuffer cmd, const WaveObstacleImage& source);

  const WaveSurface& surface() const;
  WaveBlendTarget blendTarget() const;
  WaveStateImages stateImages() const;

  // Cells found not finite (NaN or infinite) and reset to 0 since create, counted on the GPU. Every
  // height a step writes is finite (a non-finite result, a neighbour's NaN included, is written as 0),
  // so bad values can only enter between records (a blend image holding one, a write from outside) and
  // the first step of each record counts the cells it finds holding one: each bad value once, and it
  // never spreads past that step. nonFiniteCells() is as of the frame recorded
  // framesInFlight record() calls ago (complete by the frames-in-flight rule, so this reads host
  // memory without a stall). nonFiniteCellsWhenIdle() is as of the latest record(): call it only when
  // that command buffer has completed (e.g. after vkQueueWaitIdle in a tool or test).
  uint32_t nonFiniteCells() const;
  uint32_t nonFiniteCellsWhenIdle() const;

  // Changes the wave speed and the damping from the next record() on (a tool's sliders, weather),
  // validated exactly as create() validates them: a k over the bound is the same error, and on any
  // error nothing changes. The step rate may be raised again if raiseStepRateForStability is set. With
  // a description that gave k directly (courantSquared > 0), waveSpeed must be 0 and only the damping
  // changes.
  Status setPhysics(float waveSpeed, float dampingPerSecond);

  // The parameters in effect (after derivation and any automatic raise of the step rate).
  float courantSquared() const;   // k per step
  float dampingPerStep() const;   // d per step
  double stepRate() const;        // steps per second
  uint64_t stepsRecorded() const; // since create
  uint64_t framesRecorded() const;
  // Temporal blocking as resolved from the description: the most steps a dispatch advances (1: the
  // one-step path), and the kernel the blocked step runs (never automatic; used when the limit is > 1).
  uint32_t substepsPerDispatch() const;
  WaveBlockedKernel blockedKernel() const;
  // The rows a register strip walks (WaveSimDesc::stripRows resolved); 0 when the strips do not run.
  uint32_t stripRows() const;

  struct State;

 private:
  explicit WaveSim(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace glint

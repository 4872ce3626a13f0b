// Structs and bindings shared by C++ and GLSL: defined once, std140-compatible (vec4/mat4 only).
#ifndef HYBRID_BINDINGS_H
#define HYBRID_BINDINGS_H

#ifdef __cplusplus
#include <glm/glm.hpp>
namespace hybrid::gpu {
using vec4 = glm::vec4;
using mat4 = glm::mat4;
using uint = uint32_t;
using uvec4 = glm::uvec4;
#endif

#define MAX_LIGHTS 8
#define LIGHT_DIRECTIONAL 0.0
#define LIGHT_POINT 1.0
#define LAYER_SKY 0.0
#define LAYER_MESH 1.0
#define LAYER_SDF 2.0
#define LAYER_SPLAT 3.0
#define COMPUTE_GROUP_X 8
#define COMPUTE_GROUP_Y 8

// Set 0 bindings. Every pass uses the same numbers for what it shares.
#define BINDING_FRAME 0        // FrameUniforms
#define BINDING_SCENE 1        // scene parameters: vec4 P[] (see compile/sdf_program.h)
#define BINDING_DEPTH 2        // D32 reversed-Z depth (sampled)
#define BINDING_GALBEDO 3      // rgb albedo, a metallic
#define BINDING_GNORMAL 4      // xyz world normal, w roughness
#define BINDING_GEMISSIVE 5    // rgb emissive, a fast-AO factor
#define BINDING_GAUX 6         // x layer, y primary steps, z evaluations, w the object: top-level SDF node, then mesh instance (-1: none)
#define BINDING_HDR 7          // lit colour (storage)
#define BINDING_REFLECTION 8   // reflected radiance (storage), a = hit
#define BINDING_OUTPUT 9       // final colour (storage)
#define BINDING_SKY 10         // sky cubemap
#define BINDING_RASTER_DEPTH 11  // R32F copy of the mesh depth (the SDF march's bound)
#define BINDING_CULL_PARAMS 12   // texel buffer: grid header, then every scene parameter (culled roots read it)
#define BINDING_CULL_LISTS 13    // texel buffer: the culling grid's lists (compile/sdf_cull.h)
#define BINDING_MESH_INSTANCES 14  // texel buffer: mesh-field header, then a record per instance (render/mesh_fields.h)
#define BINDING_MESH_CELLS 15      // texel buffer: every mesh field's cells (brick slot, distance)
#define BINDING_MESH_BRICKS 16     // texel buffer (R16F): every mesh field's bricks, in voxel units
#define BINDING_CONE_START 21        // the cone prepass's safe start per tile (render/cone_pass.cpp)
#define CONE_TILE 8                  // output pixels per side of a cone prepass tile
#define BINDING_SAMPLED_COLOR 17     // temporal pass: the samples, packed (lib/packing.glsl)
#define BINDING_HISTORY_COLOR 18     // the last frame's colour, before blended meshes (linear filter)
#define BINDING_HISTORY_GEOMETRY 19  // the last frame's geometry, packed (lib/packing.glsl)
#define BINDING_GEOMETRY_OUT 20      // this frame's geometry (storage)
#define BINDING_CLOUD_RECORDS 22     // texel buffer: a record per cloud volume (render/cloud_volumes.h)
#define BINDING_CLOUD_CELLS 23       // texel buffer: every cloud's cells (brick, gap to the nearest brick)
#define BINDING_CLOUD_BRICKS 24      // texel buffer (RGBA16F): density, a voxel with its +x, +y, +xy neighbours
#define BINDING_TRANSMITTANCE 25     // R32F storage: what the primary ray sees through the clouds (AOV)
#define BINDING_CLOUD_GRID 26        // RGBA16F storage: below clouds.scale 1, the clouds' light (rgb) and transmittance per grid pixel
#define BINDING_CLOUD_GRID_DEPTH 27  // R32F storage: the distance each grid pixel's ray was marched to
#define BINDING_CLOUD_READS 28       // RGBA32F storage (xy): density lookups and voxel reads per output pixel (a grid ray's, at its block's first pixel)
#define BINDING_CLOUD_LIGHT_MAP 29    // texel buffer (RGBA16F): each cloud's optical depth toward each sun on a lattice, neighbour texels
#define BINDING_CLOUD_LIGHT_SCRATCH 30  // storage buffer (float): the light-map pass's lattice values, before packing
#define BINDING_CLOUD_LIGHT_OUT 31      // storage buffer (uvec2): the light map as the pass writes it (the texel buffer's memory)
#define BINDING_CLOUD_SKY 32           // RGBA16F: the clouds seen from the camera (rgb light, a transmittance)
#define CLOUD_SKY_WIDTH 64              // its texels: azimuth
#define CLOUD_SKY_HEIGHT 32             //   and elevation
#define BINDING_CLOUD_GRID_SAMPLED 33        // the clouds' grid and its depth as the composite reads them (filtered, gathered)
#define BINDING_CLOUD_GRID_DEPTH_SAMPLED 34
#define BINDING_CLOUD_GRID_HISTORY 35        // the last frame's clouds' grid and its depth (temporal reuse)
#define BINDING_CLOUD_GRID_DEPTH_HISTORY 36
#define BINDING_CLOUD_FALLBACK 37  // storage buffer: the composite's pixels that no grid sample matches, and their dispatch
#define BINDING_CLOUD_NANOVDB 38   // texel buffer (R32UI): clouds.layout nanovdb, every volume's NanoVDB grid
#define BINDING_OBJECT_MOTION 40      // texel buffer (RGBA32F): per top-level SDF node, then mesh instance, where its points were in the last frame (temporal pass)
#define BINDING_SPLAT_POINTS 41       // storage buffer (the SDF pass: texel buffer): splat mode's points, two vec4 each (render/splat_points.h)
#define BINDING_SPLAT_VISIBILITY 42   // storage buffer (the SDF pass: RG32UI texel buffer), a uint64 per output pixel: the nearest point's depth bits and index
#define BINDING_SPLAT_CELLS 43        // storage buffer (vec4): the sampler's cells of two levels, centre and half size
#define BINDING_SPLAT_COUNTERS 44     // storage buffer: the sampler's counts and dispatches (SplatCounters)
#define BINDING_SPLAT_POINT_CELLS 45  // storage buffer (vec4): the cell each point was sampled in, centre and half size (an edit's resampling keeps the points of the cells it did not touch)
#define BINDING_MESH_POINTS 46            // texel buffer (RGBA32F): glTF point clouds' points, four texels each (render/mesh_points.h)
#define BINDING_MESH_POINT_VISIBILITY 47  // storage buffer (the resolve: RG32UI texel buffer), a uint64 per output pixel: the nearest point's depth bits and index
#define BINDING_TEMPORAL_TILES 48  // storage buffer: the temporal pass's tiles, sky and not (shaders/temporal_tiles.comp.glsl)
#define BINDING_LIGHTING_TILES 49  // storage buffer: the lighting pass's tiles, with the mesh fields and without (shaders/lighting_tiles.comp.glsl)
#define BINDING_LIGHTING_TILE_BOUNDS 50  // storage buffer (uint): each of those tiles' bounds (LIGHTING_TILE_BOUND_UINTS each)
#define BINDING_MESH_LIGHT_MAP 51      // texel buffer (RG32UI): each mesh instance's closest approach toward each light on a lattice, neighbour texels (render/mesh_fields.h)
#define BINDING_MESH_LIGHT_SCRATCH 52  // storage buffer (vec2): the mesh light-map pass's lattice values, before packing
#define BINDING_MESH_LIGHT_OUT 53      // storage buffer (uvec2): the mesh light maps as the pass writes them (the texel buffer's memory)
#define BINDING_SPLAT_KEEP 54  // uniform buffer: what a splat sampling keeps of the last one (SplatKeepParams)
#define BINDING_SPLAT_FREE_SLOTS 55  // storage buffer (uint): the point slots a sampling fills first, those the keep pass freed or found empty
#define BINDING_RESOLVE_TILES 56  // storage buffer: the lighting's tiles sorted for the reflection resolve, blurred and not (shaders/lighting_tiles.comp.glsl)
#define BINDING_SURFACE_DEPTH_OUT 39  // R32F storage: below render scale 1, the temporal pass's surfaces as reversed-Z depth (what the clouds march to)
#define CLOUD_RECORD_TEXELS 8
#define MAX_CLOUD_VOLUMES 16  // a scene's volumes (each ray sorts the boxes it crosses)
// The temporal pass's variants (a specialisation constant: llvmpipe pays for a branch not taken).
#define HISTORY_NONE 0       // nothing to reuse (first frame, new structure, resize)
#define HISTORY_REPROJECT 1  // the camera or the scene moved: reproject, reject, clamp
#define HISTORY_STILL 2      // nothing moved since the last frame: its pixels stand where they were
#define HISTORY_CONVERGED 3  // and every pixel has been shaded since: each is as it was, or its new sample
#define HISTORY_MODES 4
// How the temporal pass carries moved objects' history (a specialisation constant too): no top-level
// node or mesh instance moved (the camera's motion alone: 2 ms less at 640x360 on llvmpipe), or
// some did (the object motion texel buffer, three fetches a point). (Picking the maps of up to four
// moved objects from the frame uniforms by selects was measured slower than the fetches.)
#define MOTION_NONE 0
#define MOTION_ANY 1
#define MOTION_MODES 2
// Which tiles a temporal dispatch covers (a specialisation constant too): all of them, those that
// see only the sky, or those that see a surface, by two bits: nothing moved there (drawn by the
// variant with MOTION_NONE), no mesh pixel there (the mesh G-buffer's reads compiled out). Tile
// list TILES - 1 holds them (shaders/temporal_tiles.comp.glsl).
#define TILES_ALL 0
#define TILES_SKY 1
#define TILES_SURFACE 2
#define TILES_STILL_BIT 1
#define TILES_NO_MESH_BIT 2
#define TILE_MODES 6
#define TEMPORAL_TILE_LISTS 5
// Which of the lighting's tiles a resolve dispatch covers (a specialisation constant too): all of
// them, those with a pixel that marched a reflection ray (blurred: the list's first half) or those
// with none (their second half: no pixel's reflection is blurred, and the shader reads no taps).
#define RESOLVE_ALL 0
#define RESOLVE_BLURRED 1
#define RESOLVE_PLAIN 2
#define RESOLVE_MODES 3
#define LIGHTING_TILE 8  // the lighting pass's pixels per side of a tile (with the mesh fields or without)
#define LIGHTING_TILE_BOUND_UINTS 4  // a tile's depth range, reflection directions, whether a mesh is drawn there (shaders/lighting_tiles.comp.glsl)
// The lighting shader's variants (bits; FrameUniforms::options.w: those its tiles split by, and
// the full one's, four bits up): with the meshes' fields (of every instance, or of the one the
// tile's rays can reach; their shadows from the light maps alone where no pixel is a mesh's),
// with reflection rays marched.
#define LIGHTING_VARIANT_FIELDS 1
#define LIGHTING_VARIANT_REFLECTIONS 2
#define LIGHTING_VARIANT_ONE_MESH 4  // (with FIELDS: the tile's rays can reach one instance, the point's w)
#define LIGHTING_VARIANT_MAPS_ONLY 8  // (FIELDS alone, light maps: no mesh pixel in the tile, no map stale)
#define LIGHTING_VARIANTS 16
// What the lighting shader marches (FrameUniforms::options.z, bits): its tiles' test needs to know.
#define LIGHTING_RAYS_SHADOW 1
#define LIGHTING_RAYS_REFLECTION 2
#define LIGHTING_RAYS_AO 4
#define TEMPORAL_TILE 8  // a tile's blocks along each axis (the temporal pass's workgroup)
#define MESH_RECORD_TEXELS 10      // texels per mesh instance record
#define MESH_BRICK_STORED 10       // values per axis of a stored brick (8 and its apron)

// Mesh passes (their own set layout): the frame, one material, its five textures.
#define MESH_BINDING_FRAME 0
#define MESH_BINDING_MATERIAL 1
#define MESH_BINDING_BASE_COLOR 2
#define MESH_BINDING_METAL_ROUGH 3
#define MESH_BINDING_NORMAL 4
#define MESH_BINDING_OCCLUSION 5
#define MESH_BINDING_EMISSIVE 6
#define ALPHA_OPAQUE 0
#define ALPHA_MASK 1
#define ALPHA_BLEND 2

struct GpuLight {
  vec4 positionOrDirection;  // xyz: point position or direction the light travels; w: type
  vec4 colorRadius;          // rgb: colour * intensity; w: radius (point) or angular radius (directional)
};

struct FrameUniforms {
  mat4 viewProjRel;     // camera-relative world → clip (reversed Z, Vulkan y down)
  vec4 cameraPosition;  // xyz; w: tan(fov_y / 2)
  vec4 cameraRight;     // xyz; w: aspect (W / H)
  vec4 cameraUp;        // xyz; w: near
  vec4 cameraForward;   // xyz; w: far
  vec4 resolution;      // W, H, 1/W, 1/H
  vec4 march;           // max steps, epsilon scale (pixel footprints), march far, pixel angle (rad)
  vec4 shadow;          // max steps, softness k, reflection max steps, reflection blur (px)
  vec4 ambientOcclusion;  // samples, distance, ambient scale, exposure
  vec4 skyZenith;       // rgb; w: sky type (0 gradient, 1 cubemap)
  vec4 skyHorizon;      // rgb; w: intensity
  vec4 skyGround;       // rgb; w: light count
  vec4 options;         // x: 1 when the SDF march stops at the raster depth; y: the roughest surface a reflection ray leaves; z: LIGHTING_RAYS_* bits; w: the lighting's split
  vec4 tracer;          // hit epsilon per metre of distance, minimum epsilon (m), over-relaxation omega
  // Reduced render scale: the SDF and lighting passes shade output pixel stride * p + phase for
  // their pixel p (identity at scale 1).
  vec4 sampling;        // x stride, yz phase
  vec4 sampledSize;     // the sampled grid's W and H; z the epoch (frames since anything moved share it)
  mat4 prevViewProjRel; // this frame's camera-relative position -> the last frame's clip space
  // The lighting's mesh fields (lib/mesh_field.glsl): x instances, y the largest voxel of an
  // instance (world units), z the first instance record (after the mesh shapes'), w a reflection
  // ray's step cap in a mesh's field (reflection.mesh_steps). Read here, not
  // from their texel buffer: every distance the rays take needs them.
  vec4 meshFields;
  // The clouds pass (shaders/lib/clouds.glsl): x volumes, y the transmittance a ray stops below,
  // z light steps, w 1 for a dense march (no empty cell skipped: the baseline); and the sky's
  // ambient radiance (rgb) that the clouds scatter, with (w) the radius of the sphere around the
  // map's eye that the clouds' sky map is seen on; and the directions the map covers (the clouds'
  // bounds seen from its eye): azimuth about -z toward +x, its centre and half-width, then the
  // least and greatest elevation, radians (render/cloud_volumes.h); and (xyz) the eye it was drawn
  // from, relative to the render origin (the camera's, or where it was a few centimetres ago).
  vec4 clouds;
  vec4 cloudAmbient;
  vec4 cloudSky;
  vec4 cloudSkyEye;
  // Where the SDF map's surfaces can be (compile/sdf_program.h, SceneExtent): a sphere holding every
  // bounded top-level node (xyz centre, w radius; w < 0: unknown, rays march to their end) and the
  // top-level planes (xyz unit normal, w offset; a zero normal: none). Rays end where the scene does.
  vec4 sceneSphere;
  vec4 scenePlanes[2];
  // A sphere holding the glass (the transmissive top-level nodes; w < 0: unbounded): where shadow
  // rays march it (lib/march.glsl's glassShadow).
  vec4 glassSphere;
  GpuLight lights[MAX_LIGHTS];
};

// A glTF material: factors, which UV set each texture reads, and each texture's UV transform
// (KHR_texture_transform) as the two rows of a 2x3 matrix.
struct GpuMaterial {
  vec4 baseColor;
  vec4 emissive;     // rgb (times emissive strength); a: alpha cutoff
  vec4 factors;      // metallic, roughness, normal scale, occlusion strength
  vec4 texCoords;    // UV set of base colour, metal-roughness, normal, occlusion
  vec4 options;      // x: UV set of emissive, y: alpha mode, z: has tangents (per draw, unused), w: 0
  vec4 uvTransform[10];  // texture k: rows 2k and 2k+1
};

// Per draw: the instance's world matrix and its normal matrix (inverse transpose), camera-relative.
struct MeshPush {
  mat4 world;        // world-from-local, with the camera position subtracted
  mat4 normalMatrix; // its 3 x 3; [3][3]: the instance's object (the temporal pass's motion: after the top-level SDF nodes)
};

// Splat mode's sampler and splat pass (render/splat_pass.cpp): the cells listed per level (two
// lists, in turn), the leaves found, the points, what did not fit, and the indirect dispatches of
// the next level, of the leaves' points and of the splat.
#define SPLAT_GROUP 64
#define SPLAT_POINT_GROUP 256  // (the splat and the keep pass: a point each; fewer groups, 5 % faster on llvmpipe)
// What a sampling keeps of the last one's points (lib/splat_keep.glsl): the boxes the edits
// touched, up to SPLAT_DIRTY_BOXES (the first's w: 1 when something is kept, 0 when sampling
// afresh; an unused box is at infinity) and the camera the points were sampled
// from, as FrameUniforms has it (eye and tan(fov/2), right and aspect, up and near, forward and
// march far; eye.w < 0: the same camera as now). A uniform buffer, not SplatCounters' fields:
// llvmpipe reads a storage buffer lane by lane even where every lane reads one address, a uniform
// buffer once (the keep tests' 24 floats, read per cell and per point, were a fifth of the
// sampler's time on an orbit).
// (Several boxes, not their union: the game's marble and its course's spinning pillar, 15 m apart,
// made a box over most of the view, sampled again at every frame.)
#define SPLAT_DIRTY_BOXES 4
struct SplatKeepParams {
  vec4 dirtyMin[SPLAT_DIRTY_BOXES], dirtyMax[SPLAT_DIRTY_BOXES];
  vec4 lastEye, lastRight, lastUp, lastForward;
};
// The points stay in their slots from one sampling to the next: a sampling that keeps part of the
// last one frees the slots of the points it does not keep (and lists the slots already empty), and
// fills those first, then the slots past the last one used. The splat reads every slot up to that
// one and skips the empty ones (a radius of 0).
struct SplatCounters {
  uint cells[2];
  uint points;        // the slots in use and empty up to the last one used (the splat reads those)
  uint droppedCells;  // cells not split for want of room (their surface has no points)
  uint droppedPoints; // beyond splat.budget
  uint previousPoints; // `points` before this sampling (the slots the keep pass reads; 0 afresh)
  uint sampledCells;   // cells the sampler read (a resampling after an edit: only those near the nodes it touched)
  uint keptPoints;     // points kept from the last sampling
  uvec4 sampleDispatch;  // groups of SPLAT_GROUP cells of the next level
  uvec4 splatDispatch;   // groups of SPLAT_POINT_GROUP slots
  uvec4 leafDispatch;    // groups of SPLAT_GROUP leaves (the pass that moves them onto the surface)
  uint leaves;           // leaf cells found, those beyond splat.budget too (the room for them)
  uint placed;           // points this sampling made, those beyond splat.budget too
  uint freeSlots;        // the empty slots below previousPoints, listed (BINDING_SPLAT_FREE_SLOTS)
  uint zero;             // always 0: what the sampler's branches on its uniforms add (lib/splat_keep.glsl's splatOpaque)
  uint holes, moved;     // the compaction's (splat_compact.comp.glsl): empty slots listed below the new end, points moved
  uint pad0, pad1;
};

#ifdef __cplusplus
static_assert(sizeof(SplatCounters) == 112);
static_assert(sizeof(SplatKeepParams) == (2 * SPLAT_DIRTY_BOXES + 4) * 16);
static_assert(sizeof(GpuMaterial) == 15 * 16);
static_assert(sizeof(MeshPush) == 128);
static_assert(sizeof(GpuLight) == 32);
static_assert(sizeof(FrameUniforms) == 2 * 64 + 24 * 16 + MAX_LIGHTS * 32);
}  // namespace hybrid::gpu
#endif
#endif

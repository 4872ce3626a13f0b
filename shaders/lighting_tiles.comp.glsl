#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_arithmetic : require
// What each of the lighting pass's tiles (LIGHTING_TILE x LIGHTING_TILE of its pixels) needs, so
// that it is drawn with the variant of the lighting shader that has that and no more: the meshes'
// fields, where a ray can reach one; the reflection rays' march, where a pixel is smooth enough to
// march one (reflection.max_roughness). (On llvmpipe a branch skips no code: every pixel paid for
// each instance's lookups, on rays nowhere near it, and for a reflection ray's hit shading where
// it marched none, until the variants went to draws of their own.)
//
// Two dispatches. First an invocation per pixel: each tile's bounds, its lit pixels' depth range
// and the bins of its reflection rays' directions (a subgroup's reduced, then one atomic each).
// Then an invocation per tile: its variant from its bounds (none: nothing lit, sky only), and the
// tile listed for that variant's draw as a point of the tile's size. (A test per pixel cost a third
// of what it saved. Each tile as two triangles made the lighting pass half as slow again, rows of
// tiles alike as two triangles each a tenth: llvmpipe shades a 4 x 4 block that a triangle's edge
// cuts once for each triangle, and a point has no diagonal.)
//
// The tests are conservative, so that every variant draws the image the full one draws:
// - a tile's surface points lie inside the frustum piece of its pixels' rays between its depths,
//   so in the sphere (c, r) around its eight corners; a ray from any of them meets a box only if
//   the ray from c meets the box grown by r, and a segment from one to a point light lies within r
//   of the segment from c;
// - the rays start off the surface along the normal, by at most twice the lighting's offset (once
//   for the offset, once for the push out of a crevice) plus a mesh field's surface offset: the
//   boxes are grown by that too;
// - shadow rays (toward each light, to it or the march's end) and reflection rays (on surfaces
//   smooth enough to march one, within the cone around their directions' bins) see a field only
//   inside its box; an AO sample at height h counts only what is nearer than h, and a field's
//   distance is at least the distance to its box: a box farther than twice ao.distance cannot
//   occlude;
// - with light maps, a shadow ray takes a step of an instance's field only from a mesh's own pixel
//   or where the instance's maps are stale (the instance or a light moving): a tile with neither
//   takes the maps alone (LIGHTING_VARIANT_MAPS_ONLY).
#include "shared/bindings.h"
layout(set = 0, binding = BINDING_FRAME, std140) uniform FrameBlock { FrameUniforms frame; };
#include "lib/camera.glsl"
#include "lib/mesh_instances.glsl"
layout(constant_id = 0) const bool LIST = false;  // the second dispatch: an invocation per tile
layout(local_size_x = LIGHTING_TILE, local_size_y = LIGHTING_TILE) in;
layout(set = 0, binding = BINDING_DEPTH) uniform sampler2D depthTex;
layout(set = 0, binding = BINDING_GNORMAL) uniform sampler2D gNormal;
layout(set = 0, binding = BINDING_GAUX) uniform sampler2D gAux;
layout(set = 0, binding = BINDING_LIGHTING_TILES, std430) buffer Tiles {
  // A draw per variant (LIGHTING_VARIANT_* bits): (vertexCount, instanceCount, firstVertex,
  // firstInstance), its points from point[variant x tiles].
  uvec4 draws[LIGHTING_VARIANTS];
  vec4 point[];          // a tile's point: its centre in normalised device coordinates, its size in pixels
} tiles;
// Per tile, from 0: the largest reversed depth of a lit pixel, the smallest's complement (both by
// atomicMax), which of the reflection directions' bins its rays go in and whether a mesh's pixel is
// there (atomicOr).
layout(set = 0, binding = BINDING_LIGHTING_TILE_BOUNDS, std430) buffer Bounds { uint bounds[]; };
// The tiles again for the reflection resolve (a workgroup per tile): those with a pixel that marched
// a reflection ray, whose reflections the resolve blurs, and the rest, where no pixel's is blurred
// (lib/resolve.glsl) and a shader with no taps draws them.
layout(set = 0, binding = BINDING_RESOLVE_TILES, std430) buffer ResolveTiles {
  uvec4 blurredDispatch;  // (x: the tiles listed from list[0]; y, z: 1)
  uvec4 plainDispatch;    // (x: the tiles listed from list[tiles]; y, z: 1)
  uint list[];
} resolveTiles;

// The directions' bins: a cube's faces (the axis and its sign), each in four quadrants.
uint directionBin(vec3 d) {
  vec3 a = abs(d);
  int axis = a.x >= a.y && a.x >= a.z ? 0 : a.y >= a.z ? 1 : 2;
  float u = d[(axis + 1) % 3], v = d[(axis + 2) % 3];
  return uint(8 * axis + 4 * int(d[axis] < 0.0) + int(u < 0.0) + 2 * int(v < 0.0));
}
// A bin's directions' corners (its quadrant of a face: the axis, then the next two at 0 or 1).
vec3 binCorner(int bin, int k) {
  int axis = bin / 8;
  vec3 c;
  c[axis] = (bin & 4) != 0 ? -1.0 : 1.0;
  c[(axis + 1) % 3] = (k & 1) != 0 ? ((bin & 1) != 0 ? -1.0 : 1.0) : 0.0;
  c[(axis + 2) % 3] = (k & 2) != 0 ? ((bin & 2) != 0 ? -1.0 : 1.0) : 0.0;
  return normalize(c);
}

void boundPixel(ivec2 px, ivec2 size, ivec2 count) {
  bool inside = all(lessThan(px, size));
  float d = inside ? texelFetch(depthTex, px, 0).r : 0.0;
  vec4 nr = inside ? texelFetch(gNormal, px, 0) : vec4(0.0);
  bool lit = d > 0.0;  // (the sky is not lit)
  bool reflects = lit && (int(frame.options.z) & LIGHTING_RAYS_REFLECTION) != 0 && nr.w <= frame.options.y &&
                  dot(nr.xyz, nr.xyz) > 0.0;
  vec3 r = reflect(normalize(pixelRay(vec2(outputPixel(px)))), normalize(nr.xyz));
  uint nearest = subgroupMax(lit ? floatBitsToUint(d) : 0u), farthest = subgroupMax(lit ? ~floatBitsToUint(d) : 0u);
  uint bins = subgroupOr(reflects ? 1u << directionBin(r) : 0u);
  uint meshPixel = subgroupOr(lit && (inside ? texelFetch(gAux, px, 0).x : 0.0) == LAYER_MESH ? 1u : 0u);
  ivec2 tile = px / LIGHTING_TILE;
  int at = (tile.y * count.x + tile.x) * LIGHTING_TILE_BOUND_UINTS;
  if (nearest != 0u && subgroupElect()) {
    atomicMax(bounds[at], nearest);
    atomicMax(bounds[at + 1], farthest);
    atomicOr(bounds[at + 2], bins);
    atomicOr(bounds[at + 3], meshPixel);
  }
}

// Whether the segment from o along d (local; t in [0, tEnd], t the world distance) meets the box.
bool segmentMeets(vec3 lo, vec3 hi, vec3 o, vec3 d, float tEnd) {
  vec3 inv = 1.0 / mix(d, vec3(1e-20), lessThan(abs(d), vec3(1e-20)));
  vec3 a = (lo - o) * inv, b = (hi - o) * inv;
  vec3 near = min(a, b), far = max(a, b);
  float entry = max(max(near.x, near.y), near.z), exit = min(min(far.x, far.y), far.z);
  return entry <= exit && exit >= 0.0 && entry <= tEnd;
}

// Whether a ray from within r of c, in a direction within the cone (unit axis, cos of its half
// angle), can meet the sphere (centre, radius).
bool coneMeets(vec3 c, float r, vec3 axis, float cosAngle, vec4 sphere) {
  vec3 to = sphere.xyz - c;
  float dist = length(to), grown = sphere.w + r;
  if (dist <= grown || cosAngle <= 0.0) return true;  // (a cone wider than a half space: anywhere)
  // The cone widened by the angle the sphere subtends: cos(a + b) from the cosines and sines.
  float sinA = sqrt(max(1.0 - cosAngle * cosAngle, 0.0)), sinB = grown / dist, cosB = sqrt(max(1.0 - sinB * sinB, 0.0));
  float cosWidened = cosAngle * cosB - sinA * sinB;
  return dot(axis, to) >= cosWidened * dist;
}

// Tile t's variant: the full one's bits where the tiles do not split, else what its rays need (-1:
// nothing lit); with LIGHTING_VARIANT_ONE_MESH, `mesh` is the one instance its rays can reach.
int sortTile(int t, ivec2 size, ivec2 count, out int mesh) {
  mesh = 0;
  int at = t * LIGHTING_TILE_BOUND_UINTS;
  uint dMax = bounds[at];
  if (dMax == 0u) return -1;
  float zNear = linearDepth(uintBitsToFloat(dMax)), zFar = linearDepth(uintBitsToFloat(~bounds[at + 1]));
  // The frustum piece's corners: the tile's corner pixels' rays at both depths.
  ivec2 tile = ivec2(t % count.x, t / count.x), first = tile * LIGHTING_TILE, last = min(first + LIGHTING_TILE, size) - 1;
  vec3 lo = vec3(1e30), hi = vec3(-1e30);
  float longest = 0.0;
  for (int k = 0; k < 4; ++k) {
    vec3 ray = pixelRay(vec2(outputPixel(ivec2((k & 1) != 0 ? last.x : first.x, (k & 2) != 0 ? last.y : first.y))));
    longest = max(longest, length(ray));
    lo = min(lo, min(ray * zNear, ray * zFar)), hi = max(hi, max(ray * zNear, ray * zFar));
  }
  vec3 c = frame.cameraPosition.xyz + 0.5 * (lo + hi);
  float offset = 2.0 * max(4.0 * frame.march.y * frame.march.w * zFar * longest, 1e-4) + 2.0 * frame.meshFields.y;
  float radius = 0.5 * length(hi - lo) + offset;
  // The reflection rays' cone: around their directions' bins, through the bins' corners.
  uint bins = bounds[at + 2];
  bool reflects = bins != 0u;
  vec3 sum = vec3(0.0);
  for (int b = 0; b < 24; ++b)
    for (int k = 0; (bins & (1u << b)) != 0u && k < 4; ++k) sum += binCorner(b, k);
  vec3 axis = normalize(sum + vec3(1e-20));
  float cosAngle = 1.0;
  for (int b = 0; b < 24; ++b)
    for (int k = 0; (bins & (1u << b)) != 0u && k < 4; ++k) cosAngle = min(cosAngle, dot(axis, binCorner(b, k)));
  int flags = int(frame.options.z);  // LIGHTING_RAYS_*: what the lighting shader marches
  float aoReach = (flags & LIGHTING_RAYS_AO) != 0 ? 2.0 * frame.ambientOcclusion.y : -1e30;
  int reached = 0;  // (instances this tile's rays can reach; mesh: the last of them)
  bool stale = false;  // (a reached instance's light maps, texel 9.w, lib/mesh_field.glsl)
  for (int i = 0; i < int(frame.meshFields.x); ++i) {
    bool any = false;
    MeshInstance m = meshInstance(i);
    mat3x4 rows = mat3x4(m.row0, m.row1, m.row2);
    vec3 local = vec4(c, 1.0) * rows;
    float scale = m.field.first.w;  // (the smallest: a world ball maps inside a local one of radius / scale)
    vec3 boxLo = m.field.box.xyz - radius / scale, boxHi = brickFieldBoxMax(m.field) + radius / scale;
    vec3 away = max(boxLo - local, 0.0) + max(local - boxHi, 0.0);
    any = any || length(away) * scale < aoReach;
    for (int k = 0; (flags & LIGHTING_RAYS_SHADOW) != 0 && k < int(frame.skyGround.w); ++k) {
      GpuLight light = frame.lights[k];
      bool directional = light.positionOrDirection.w == LIGHT_DIRECTIONAL;
      vec3 toward = directional ? -light.positionOrDirection.xyz : light.positionOrDirection.xyz - c;
      float end = directional ? frame.march.z : length(toward);
      any = any || segmentMeets(boxLo, boxHi, local, vec4(toward / max(length(toward), 1e-20), 0.0) * rows, end);
    }
    any = any || reflects && coneMeets(c, radius, axis, cosAngle, texelFetch(meshInstances, meshInstanceRecord(i) + 8));
    reached += any ? 1 : 0;
    stale = stale || any && texelFetch(meshInstances, meshInstanceRecord(i) + 9).w > 0.0;
    mesh = any ? i : mesh;
  }
  int split = int(frame.options.w) & 15, full = int(frame.options.w) >> 4;
  bool mapsOnly = reached > 0 && bounds[at + 3] == 0u && !stale;  // (no ray starts on an instance)
  int needs = (reached > 0 ? LIGHTING_VARIANT_FIELDS : 0) | (reached == 1 ? LIGHTING_VARIANT_ONE_MESH : 0) |
              (mapsOnly ? LIGHTING_VARIANT_MAPS_ONLY : 0) |
              (reflects ? LIGHTING_VARIANT_REFLECTIONS : 0);
  int variant = (full & ~split) | (needs & split);
  // (The maps alone are compiled without reflection rays and one mesh only: render/gpu_scene.cpp.)
  return (variant & (LIGHTING_VARIANT_REFLECTIONS | LIGHTING_VARIANT_ONE_MESH)) != 0 ? variant & ~LIGHTING_VARIANT_MAPS_ONLY : variant;
}

// Tile t sorted, and listed for its variant's draw as a point of its size at its centre (less a
// quarter pixel: the centre of a tile cut by the target's edge stays inside, and a point covers the
// same pixel centres).
void listTile(int t, ivec2 size, ivec2 count) {
  int mesh;
  int variant = sortTile(t, size, count, mesh);
  vec2 centre = (vec2(t % count.x, t / count.x) * float(LIGHTING_TILE) + 0.5 * float(LIGHTING_TILE) - 0.25) / vec2(size) * 2.0 - 1.0;
  if (variant >= 0)
    tiles.point[variant * count.x * count.y + atomicAdd(tiles.draws[variant].y, 1u)] = vec4(centre, float(LIGHTING_TILE), float(mesh));
  // (The bins: its pixels that marched a reflection ray, each binned by its direction.)
  if (bounds[t * LIGHTING_TILE_BOUND_UINTS + 2] != 0u) resolveTiles.list[atomicAdd(resolveTiles.blurredDispatch.x, 1u)] = uint(t);
  else resolveTiles.list[count.x * count.y + atomicAdd(resolveTiles.plainDispatch.x, 1u)] = uint(t);
}

void main() {
  ivec2 size = textureSize(depthTex, 0);
  ivec2 count = (size + LIGHTING_TILE - 1) / LIGHTING_TILE;
  int t = int(gl_GlobalInvocationID.y) * count.x + int(gl_GlobalInvocationID.x);
  if (LIST && all(lessThan(gl_GlobalInvocationID.xy, uvec2(count)))) listTile(t, size, count);
  if (!LIST) boundPixel(ivec2(gl_GlobalInvocationID.xy), size, count);
}

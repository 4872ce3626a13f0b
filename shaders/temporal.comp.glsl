#version 460
#extension GL_GOOGLE_include_directive : require
// Temporal reconstruction, below render scale 1. Each frame the SDF and lighting passes shade one
// output pixel of every stride x stride block, at a phase that cycles, so a still view has shaded
// every output pixel exactly after stride^2 frames. Until then this pass writes every output pixel
// (then only the shaded ones, in place), one invocation per block: its sampled pixel as shaded;
// each other from the last frame's output reprojected through the two cameras and this frame's
// depth (Karis 2014: rejected by depth, layer and normal, clamped to this frame's neighbouring
// samples while anything moves), else from the samples around it that see its surface. (Every
// pixel of a block has the same four samples around it: they are read once, not once a pixel.)
// Its surface: the mesh's exact depth at the pixel, or an SDF sample's tangent plane (depth- and
// normal-aware upsampling), so the mesh/SDF composite is decided per output pixel.
// Straight-line code: llvmpipe runs both sides of a branch, and image reads and writes under a
// partial mask cost several times more.
#include "shared/bindings.h"
layout(set = 0, binding = BINDING_FRAME, std140) uniform FrameBlock { FrameUniforms frame; };
#include "lib/camera.glsl"
#include "lib/packing.glsl"
#define SKY_EITHER  // (the scene's kind of sky: SKY_CUBE)
layout(constant_id = 5) const bool SKY_CUBE = false;
#include "lib/sky.glsl"

layout(local_size_x = COMPUTE_GROUP_X, local_size_y = COMPUTE_GROUP_Y) in;
layout(constant_id = 0) const int HISTORY_MODE = HISTORY_NONE;
layout(constant_id = 1) const bool SURFACE_DEPTH = false;  // (with clouds: the surfaces' depth, for them to march to)
layout(constant_id = 2) const int STRIDE = 2;  // frame.sampling.x: 2 or 4
layout(constant_id = 3) const int MOTION = MOTION_ANY;  // MOTION_*
layout(constant_id = 4) const int TILES = TILES_ALL;  // TILES_*: the tiles this dispatch covers
layout(set = 0, binding = BINDING_TEMPORAL_TILES, std430) readonly buffer Tiles {
  uvec4 dispatch[TEMPORAL_TILE_LISTS];
  uint list[];  // (list TILES - 1 from its index x the tile count: shaders/temporal_tiles.comp.glsl)
} tiles;
// A surface tile with no mesh pixel: none of its pixels reads the mesh G-buffer (there is no mesh
// there: what the full variant would read is nothing).
const bool NO_MESH = TILES == TILES_SURFACE + TILES_NO_MESH_BIT || TILES == TILES_SURFACE + TILES_NO_MESH_BIT + TILES_STILL_BIT;
layout(set = 0, binding = BINDING_SAMPLED_COLOR, rgba32ui) uniform readonly uimage2D samples;  // lib/packing.glsl
layout(set = 0, binding = BINDING_RASTER_DEPTH) uniform sampler2D rasterDepth;
layout(set = 0, binding = BINDING_GALBEDO) uniform sampler2D meshAlbedo;  // the output's mesh G-buffer
layout(set = 0, binding = BINDING_GEMISSIVE) uniform sampler2D meshEmissive;
layout(set = 0, binding = BINDING_GAUX) uniform sampler2D meshAux;  // (w: the mesh instance's object)
layout(set = 0, binding = BINDING_HISTORY_COLOR) uniform sampler2D historyColor;  // linear filter
layout(set = 0, binding = BINDING_HISTORY_GEOMETRY) uniform usampler2D historyGeometry;
layout(set = 0, binding = BINDING_OUTPUT, rgba16f) uniform writeonly image2D historyOut;
layout(set = 0, binding = BINDING_GEOMETRY_OUT, rg32ui) uniform writeonly uimage2D geometryOut;
layout(set = 0, binding = BINDING_SURFACE_DEPTH_OUT, r32f) uniform writeonly image2D surfaceDepthOut;
// Per top-level SDF node, 3 texels: the rows of the affine map from where a point on it is this
// frame to where it was in the last (render-origin coordinates; identity for one that stood still).
layout(set = 0, binding = BINDING_OBJECT_MOTION) uniform samplerBuffer objectMotion;

void storeGeometry(ivec2 q, uvec2 g) {
  imageStore(geometryOut, q, uvec4(g, 0u, 0u));
  if (SURFACE_DEPTH) imageStore(surfaceDepthOut, q, vec4(geometryLayer(g) == LAYER_SKY ? 0.0 : reversedDepth(geometryDepth(g))));
}

const float INF = 1.0 / 0.0;

struct Surface {
  float z;          // linear view depth at the output pixel (INF: sky)
  float layer;
  float object;     // its top-level SDF node or mesh instance (BINDING_OBJECT_MOTION; -1: none)
  vec3 n;
  vec3 color;       // the sample's own colour
  float distance2;  // from the output pixel to the sample's pixel, squared (output pixels)
};

// Sample s as the surface it saw, its output pixel, and its tangent plane's offset along its normal
// (camera-relative): once per block, not once per pixel that carries it.
struct Sample {
  vec3 color;
  float layer, object, z;
  vec3 n;
  ivec2 o;
  float plane;
};
Sample loadSample(ivec2 s) {
  uvec4 t = imageLoad(samples, s);
  vec2 rg = unpackHalf2x16(t.x), bl = unpackHalf2x16(t.y);
  vec2 layerObject = sampleLayerObject(bl.y);
  ivec2 o = outputPixel(s);
  vec3 n = unpackNormal(t.w);
  float z = uintBitsToFloat(t.z);
  return Sample(vec3(rg, bl.x), layerObject.x, layerObject.y, z, n, o, dot(n, pixelRay(vec2(o)) * z));
}

// Sample t carried to output pixel q along its tangent plane.
Surface carry(Sample t, ivec2 q, vec3 rayQ) {
  Surface r;
  r.color = t.color;
  r.layer = t.layer;
  r.object = t.object;
  r.n = t.n;
  float z = t.z;
  r.distance2 = dot(vec2(q - t.o), vec2(q - t.o));
  float along = dot(r.n, rayQ);
  float zq = abs(along) > 1e-6 ? t.plane / along : z;
  // (Not from a sample on the near plane, inside a solid: no surface there to follow.)
  bool follow = r.distance2 > 0.0 && zq > 0.5 * z && zq < 2.0 * z && z > frame.cameraUp.w * 1.0001;
  r.z = r.layer == LAYER_SKY ? INF : follow ? zq : z;
  return r;
}

// Whether c can be what q shows, and its rank (lower first): nothing behind the mesh at q can be,
// and a mesh sample stands for nothing (the rasterised mesh is exact at every output pixel); an
// SDF sample whose plane passes in front of the mesh ranks first, then the mesh, then by distance.
float rankOf(Surface c, float zMesh) {
  if (c.layer == LAYER_MESH || c.z > zMesh * 1.0001) return INF;
  return zMesh < INF ? 0.0 : c.distance2;
}
void pick(inout Surface best, inout float bestRank, Surface c, float rank) {
  if (rank < bestRank) best = c, bestRank = rank;
}

// The last frame's pixel of the point at depth z along this frame's ray (a direction for the sky),
// and that point's depth in the last frame's view: where the point was, on a top-level node that
// moved, and where the camera saw it from.
vec3 reproject(vec3 rayQ, float z, float object) {
  vec3 p = rayQ * z;  // camera-relative
  if (MOTION == MOTION_ANY && object >= 0.0 && z < INF) {
    int b = 3 * int(object);
    vec4 w = vec4(p + frame.cameraPosition.xyz, 1.0);
    p = vec3(dot(texelFetch(objectMotion, b), w), dot(texelFetch(objectMotion, b + 1), w), dot(texelFetch(objectMotion, b + 2), w)) -
        frame.cameraPosition.xyz;
  }
  vec4 clip = z < INF ? frame.prevViewProjRel * vec4(p, 1.0) : frame.prevViewProjRel * vec4(rayQ, 0.0);
  vec2 pixel = (clip.xy / clip.w * 0.5 + 0.5) * frame.resolution.xy - 0.5;
  return vec3(pixel, clip.w);
}

// Whether the last frame saw surface s where it reprojects to (its geometry there: g).
bool historySees(Surface s, vec3 prev, uvec2 g) {
  vec2 size = frame.resolution.xy;
  bool inside = prev.z > 0.0 && all(greaterThanEqual(prev.xy, vec2(-0.5))) && all(lessThanEqual(prev.xy, size - 0.5));
  float depth = geometryDepth(g);
  bool sameSurface = s.layer == LAYER_SKY || (abs(depth - prev.z) < 0.02 * prev.z && dot(geometryNormal(g), s.n) > 0.7);
  return inside && geometryLayer(g) == s.layer && sameSurface;
}

// The history at pixel position p (pixel centres at integers), bilinear. (Catmull-Rom from five
// bilinear reads, Jimenez 2016, blurs less each frame the camera moves, but measured on the
// default scene's orbit:90 over 60 frames it gained 0.1 dB, 33.01 against 32.93 worst, for 0.8 ms of
// this pass's 5.5 on llvmpipe; the helmet's fly:2 and the course's run alike.)
vec3 historyAt(vec2 p) { return textureLod(historyColor, (p + 0.5) * frame.resolution.zw, 0.0).rgb; }

// A sample's colour in q's terms: mesh samples come divided by their albedo; at a mesh pixel the
// others are divided by its albedo too.
vec3 inQ(Surface c, bool qMesh, vec3 albedoQ, vec3 emissiveQ) {
  return qMesh && c.layer != LAYER_MESH ? max(c.color - emissiveQ, vec3(0.0)) / albedoQ : c.color;
}
void bound(inout vec3 lo, inout vec3 hi, Surface c, bool qMesh) {
  bool comparable = qMesh || c.layer != LAYER_MESH;
  lo = comparable ? min(lo, c.color) : lo;
  hi = comparable ? max(hi, c.color) : hi;
}

void gather(inout vec4 sum, Surface c, Surface s) {
  bool same = c.layer == s.layer && (s.layer == LAYER_SKY || abs(c.z - s.z) < 0.05 * s.z);
  sum += same ? vec4(c.color, 1.0) / c.distance2 : vec4(0.0);
}

// Output pixel q, not sampled this frame, from the samples t0..t3 around it and the history.
void reconstruct(ivec2 q, Sample t0, Sample t1, Sample t2, Sample t3) {
  // The candidates: this frame's four samples around q, and the mesh at q itself (exact; with no
  // mesh, the sky, the answer when every sample saw a mesh).
  vec3 rayQ = pixelRay(vec2(q));
  Surface c0 = carry(t0, q, rayQ), c1 = carry(t1, q, rayQ), c2 = carry(t2, q, rayQ), c3 = carry(t3, q, rayQ);
  float raster = NO_MESH ? 0.0 : texelFetch(rasterDepth, q, 0).r;
  float zMesh = raster > 0.0 ? linearDepth(raster) : INF;
  // Colours are compared and mixed as what q's surface is lit by: at a mesh pixel less its emission
  // and divided by its albedo (mesh samples come so), both put back at the end; so textures stay
  // sharp in motion.
  bool qMesh = zMesh < INF;
  vec3 albedoQ = qMesh ? max(texelFetch(meshAlbedo, q, 0).rgb, vec3(MIN_ALBEDO)) : vec3(1.0);
  vec3 emissiveQ = qMesh ? texelFetch(meshEmissive, q, 0).rgb : vec3(0.0);
  c0.color = inQ(c0, qMesh, albedoQ, emissiveQ);
  c1.color = inQ(c1, qMesh, albedoQ, emissiveQ);
  c2.color = inQ(c2, qMesh, albedoQ, emissiveQ);
  c3.color = inQ(c3, qMesh, albedoQ, emissiveQ);
  Surface m = Surface(zMesh, zMesh < INF ? LAYER_MESH : LAYER_SKY, qMesh ? texelFetch(meshAux, q, 0).w : -1.0, -normalize(rayQ),
                      vec3(0.0), 0.0);
  // The mesh's normal: the nearest mesh sample's on its plane.
  float nearestMesh = INF;
  for (int i = 0; i < 4; ++i) {
    Surface c = i == 0 ? c0 : i == 1 ? c1 : i == 2 ? c2 : c3;
    bool onPlane = m.layer == LAYER_MESH && c.layer == LAYER_MESH && abs(c.z - m.z) < 0.02 * m.z && c.distance2 < nearestMesh;
    m.n = onPlane ? c.n : m.n;
    nearestMesh = onPlane ? c.distance2 : nearestMesh;
  }

  // A: what q most likely shows. B: the most likely other surface among the samples, if any.
  // (The mesh at q ranks after an SDF plane in front of it; the sky stand-in after everything.)
  float rankM = zMesh < INF ? 0.5 : 1e30;
  Surface a = m;
  float rankA = rankM;
  pick(a, rankA, c0, rankOf(c0, zMesh));
  pick(a, rankA, c1, rankOf(c1, zMesh));
  pick(a, rankA, c2, rankOf(c2, zMesh));
  pick(a, rankA, c3, rankOf(c3, zMesh));
  Surface b = a;
  float rankB = INF;
  for (int i = 0; i < 5; ++i) {
    Surface c = i == 0 ? c0 : i == 1 ? c1 : i == 2 ? c2 : i == 3 ? c3 : m;
    bool other = c.layer != a.layer || (a.layer != LAYER_SKY && abs(c.z - a.z) > 0.05 * a.z);
    float rank = i == 4 ? rankM : rankOf(c, zMesh);
    pick(b, rankB, c, other ? rank : INF);
  }

  // Where the last frame saw them (nothing moved since: q itself, exact if shaded in this epoch).
  const bool still = HISTORY_MODE == HISTORY_STILL, reprojecting = HISTORY_MODE == HISTORY_REPROJECT;  // (else none)
  vec3 prevA = still ? vec3(q, 0.0) : reproject(rayQ, a.z, a.object);
  vec3 prevB = reproject(rayQ, b.z, b.object);
  ivec2 maxPixel = ivec2(frame.resolution.xy) - 1;
  uvec2 gA = texelFetch(historyGeometry, clamp(ivec2(round(prevA.xy)), ivec2(0), maxPixel), 0).xy;
  uvec2 gB = texelFetch(historyGeometry, clamp(ivec2(round(prevB.xy)), ivec2(0), maxPixel), 0).xy;
  bool exact = still && geometryEpochTag(gA) == epochTag(uint(frame.sampledSize.z));
  bool seenA = exact || ((reprojecting || still) && historySees(a, prevA, gA));
  bool seenB = (reprojecting || still) && rankB < INF && historySees(b, prevB, gB);

  // Neither: this frame's samples on A's surface, by inverse distance (else the nearest sample: a
  // surface no sample saw, such as a mesh thinner than the grid).
  vec4 sum = vec4(0.0);
  gather(sum, c0, a);
  gather(sum, c1, a);
  gather(sum, c2, a);
  gather(sum, c3, a);
  vec3 nearest = c0.color;
  float nd = c0.distance2;
  nearest = c1.distance2 < nd ? c1.color : nearest, nd = min(nd, c1.distance2);
  nearest = c2.distance2 < nd ? c2.color : nearest, nd = min(nd, c2.distance2);
  nearest = c3.distance2 < nd ? c3.color : nearest;
  vec3 spatial = sum.w > 0.0 ? sum.rgb / sum.w : nearest;

  // While anything moves, the history is clamped to the colours of this frame's samples around q
  // (at a pixel without a mesh, the mesh samples' are not comparable: they are left out).
  vec3 lo = vec3(INF), hi = vec3(-INF);
  bound(lo, hi, c0, qMesh);
  bound(lo, hi, c1, qMesh);
  bound(lo, hi, c2, qMesh);
  bound(lo, hi, c3, qMesh);
  if (lo.x > hi.x) lo = vec3(0.0), hi = vec3(INF);
  // One filtered read, where the surface shown was seen (still: exactly q, not a filter's neighbour).
  vec2 prev = seenA ? prevA.xy : prevB.xy;
  vec3 history = max((still ? texelFetch(historyColor, q, 0).rgb : historyAt(prev)) - emissiveQ, vec3(0.0)) / albedoQ;
  vec3 color = exact ? history : seenA || seenB ? clamp(history, lo, hi) : spatial;
  Surface s = seenA || !seenB ? a : b;
  uvec2 geometry = exact ? gA : packGeometry(s.z, s.layer, s.n, 0u);
  color = color * albedoQ + emissiveQ;
  imageStore(historyOut, q, vec4(color, 1.0));
  storeGeometry(q, geometry);
}

void reconstructIn(ivec2 q, ivec2 size, Sample t0, Sample t1, Sample t2, Sample t3) {
  if (all(greaterThanEqual(q, ivec2(0))) && all(lessThan(q, size))) reconstruct(q, t0, t1, t2, t3);
}

// Output pixel q of a block that sees only the sky (shaded this frame: `sampled`).
void skyIn(ivec2 q, ivec2 size, bool sampled) {
  if (any(lessThan(q, ivec2(0))) || any(greaterThanEqual(q, size))) return;
  vec3 dir = normalize(pixelRay(vec2(q)));
  imageStore(historyOut, q, vec4(skyColor(dir), 1.0));
  storeGeometry(q, packGeometry(INF, LAYER_SKY, vec3(0.0), sampled ? uint(frame.sampledSize.z) : 0u));
}

void main() {
  int k = int(frame.sampling.x);
  ivec2 grid = ivec2(frame.sampledSize.xy);
  ivec2 size = ivec2(frame.resolution.xy);
  if (HISTORY_MODE == HISTORY_CONVERGED) {
    // Every pixel has been shaded in this epoch and nothing moved: the last frame's image is this
    // one's, written in place at the pixels shaded this frame only (one invocation per sample), as
    // shaded. Every other pixel stays as it was, untouched: a quarter of the stores (on llvmpipe,
    // each costs more than the arithmetic here).
    ivec2 s = ivec2(gl_GlobalInvocationID.xy), q = outputPixel(s);
    if (any(greaterThanEqual(s, grid)) || any(greaterThanEqual(q, size))) return;
    uvec4 t = imageLoad(samples, s);
    vec2 bl = unpackHalf2x16(t.y);
    bl.y = sampleLayerObject(bl.y).x;
    bool mesh = bl.y == LAYER_MESH;
    vec3 color = vec3(unpackHalf2x16(t.x), bl.x) * (mesh ? max(texelFetch(meshAlbedo, q, 0).rgb, vec3(MIN_ALBEDO)) : vec3(1.0)) +
                 (mesh ? texelFetch(meshEmissive, q, 0).rgb : vec3(0.0));
    imageStore(historyOut, q, vec4(color, 1.0));
    imageStore(geometryOut, q, uvec4(packGeometry(uintBitsToFloat(t.z), bl.y, unpackNormal(t.w), uint(frame.sampledSize.z)), 0u, 0u));  // (its surface depth is as it was)
    return;
  }
  // One invocation per block of k x k output pixels, the block of sample s = b - 1 (the blocks
  // left of and above the phase's first sample hold output pixels too); with tiles, the workgroup
  // is the tile its list names (shaders/temporal_tiles.comp.glsl).
  ivec2 b = ivec2(gl_GlobalInvocationID.xy);
  if (TILES != TILES_ALL) {
    ivec2 count = (grid + 1 + TEMPORAL_TILE - 1) / TEMPORAL_TILE;
    uint t = tiles.list[(TILES - 1) * count.x * count.y + gl_WorkGroupID.x];
    b = ivec2(int(t) % count.x, int(t) / count.x) * TEMPORAL_TILE + ivec2(gl_LocalInvocationID.xy);
  }
  ivec2 s = b - 1, origin = outputPixel(s);
  if (any(greaterThan(s, grid - 1))) return;
  if (TILES == TILES_SKY) {  // nothing but the sky around: each pixel the sky along its ray
#define SKY_AT(i, j) skyIn(origin + ivec2(i, j), size, (i | j) == 0 && all(greaterThanEqual(s, ivec2(0))))
    SKY_AT(0, 0), SKY_AT(1, 0), SKY_AT(0, 1), SKY_AT(1, 1);
    if (STRIDE == 4) {
      SKY_AT(2, 0), SKY_AT(3, 0), SKY_AT(2, 1), SKY_AT(3, 1), SKY_AT(0, 2), SKY_AT(1, 2);
      SKY_AT(2, 2), SKY_AT(3, 2), SKY_AT(0, 3), SKY_AT(1, 3), SKY_AT(2, 3), SKY_AT(3, 3);
    }
    return;
  }
  Sample t0 = loadSample(clamp(s, ivec2(0), grid - 1)), t1 = loadSample(clamp(s + ivec2(1, 0), ivec2(0), grid - 1));
  Sample t2 = loadSample(clamp(s + ivec2(0, 1), ivec2(0), grid - 1)), t3 = loadSample(clamp(s + ivec2(1, 1), ivec2(0), grid - 1));
  // The sampled pixel, as shaded (a mesh sample comes divided by its albedo).
  if (all(greaterThanEqual(s, ivec2(0))) && all(lessThan(origin, size))) {
    bool mesh = !NO_MESH && t0.layer == LAYER_MESH;  // (a mesh sample's pixel is a mesh pixel)
    vec3 color = t0.color * (mesh ? max(texelFetch(meshAlbedo, origin, 0).rgb, vec3(MIN_ALBEDO)) : vec3(1.0)) +
                 (mesh ? texelFetch(meshEmissive, origin, 0).rgb : vec3(0.0));
    imageStore(historyOut, origin, vec4(color, 1.0));
    storeGeometry(origin, packGeometry(t0.layer == LAYER_SKY ? INF : t0.z, t0.layer, t0.n, uint(frame.sampledSize.z)));
  }
  // The other pixels of the block, unrolled: on llvmpipe a loop's body runs under a mask, its image
  // stores go lane by lane, and the pass took twice as long.
#define RECONSTRUCT(i, j) reconstructIn(origin + ivec2(i, j), size, t0, t1, t2, t3)
  RECONSTRUCT(1, 0);
  RECONSTRUCT(0, 1);
  RECONSTRUCT(1, 1);
  if (STRIDE == 4) {
    RECONSTRUCT(2, 0), RECONSTRUCT(3, 0), RECONSTRUCT(2, 1), RECONSTRUCT(3, 1);
    RECONSTRUCT(0, 2), RECONSTRUCT(1, 2), RECONSTRUCT(2, 2), RECONSTRUCT(3, 2);
    RECONSTRUCT(0, 3), RECONSTRUCT(1, 3), RECONSTRUCT(2, 3), RECONSTRUCT(3, 3);
  }
}

#version 460
#extension GL_GOOGLE_include_directive : require
// Which of the temporal pass's tiles (8 x 8 blocks of stride x stride output pixels, one workgroup
// each) see nothing but the sky: no sample they read (their blocks' and the next row's and
// column's) saw a surface, and no output pixel in them has a mesh (a mesh thinner than the grid can
// lie between samples). Those are listed for the temporal pass's sky variant, which writes the
// sky's colour along each pixel's ray; the rest for the full reconstruction. (On llvmpipe a branch
// skips no code: a sky pixel cost the full reconstruction until the two went to dispatches of their
// own.) A surface tile whose samples saw nothing that moved since the last frame (and no mesh,
// while a mesh instance moved) is listed apart, for the variant that reprojects through the
// camera's motion alone (MOTION_NONE: the same reprojection, the identity's three fetches per
// candidate skipped: the marble rolling moved a few tiles of the course, and every tile paid); and
// one with no mesh pixel, for the variant that reads no mesh G-buffer (at each of its pixels the
// full variant would find no mesh). One invocation per tile: a few hundred, each reading its
// tile's samples and raster depth.
#include "shared/bindings.h"
layout(set = 0, binding = BINDING_FRAME, std140) uniform FrameBlock { FrameUniforms frame; };
#include "lib/camera.glsl"
#include "lib/packing.glsl"
layout(local_size_x = 64) in;
layout(constant_id = 0) const bool MESH_MOVED = false;  // a mesh instance moved since the last frame
layout(set = 0, binding = BINDING_SAMPLED_COLOR, rgba32ui) uniform readonly uimage2D samples;
layout(set = 0, binding = BINDING_RASTER_DEPTH) uniform sampler2D rasterDepth;
layout(set = 0, binding = BINDING_TEMPORAL_TILES, std430) buffer Tiles {
  // Per list (TILES_* mode - 1): the tiles listed from list[its index x tiles] (x; y, z: 1).
  uvec4 dispatch[TEMPORAL_TILE_LISTS];
  uint list[];
} tiles;
layout(set = 0, binding = BINDING_OBJECT_MOTION) uniform samplerBuffer objectMotion;

// Whether a top-level node or mesh instance moved since the last frame (its map is not the identity).
bool moved(float object) {
  int b = 3 * int(max(object, 0.0));
  bool identity = texelFetch(objectMotion, b) == vec4(1, 0, 0, 0) && texelFetch(objectMotion, b + 1) == vec4(0, 1, 0, 0) &&
                  texelFetch(objectMotion, b + 2) == vec4(0, 0, 1, 0);
  return object >= 0.0 && !identity;
}

void main() {
  ivec2 grid = ivec2(frame.sampledSize.xy), size = ivec2(frame.resolution.xy);
  int k = int(frame.sampling.x);
  ivec2 count = (grid + 1 + TEMPORAL_TILE - 1) / TEMPORAL_TILE;  // (the blocks: the samples' and one more, before the phase)
  int t = int(gl_GlobalInvocationID.x);
  if (t >= count.x * count.y) return;
  ivec2 tile = ivec2(t % count.x, t / count.x);
  ivec2 first = tile * TEMPORAL_TILE - 1, last = first + TEMPORAL_TILE - 1;  // its blocks' samples
  bool surface = false, moving = false;
  for (int y = max(first.y, 0); y <= min(last.y + 1, grid.y - 1); ++y)
    for (int x = max(first.x, 0); x <= min(last.x + 1, grid.x - 1); ++x) {
      vec2 layerObject = sampleLayerObject(unpackHalf2x16(imageLoad(samples, ivec2(x, y)).y).y);
      surface = surface || layerObject.x != LAYER_SKY;
      moving = moving || layerObject.x != LAYER_SKY && moved(layerObject.y);
    }
  ivec2 from = max(outputPixel(first), ivec2(0)), to = min(outputPixel(last) + k - 1, size - 1);
  bool mesh = false;  // (a mesh pixel's candidate is its instance, whichever: any that moved counts)
  for (int y = from.y; y <= to.y; ++y)
    for (int x = from.x; x <= to.x; ++x) mesh = mesh || texelFetch(rasterDepth, ivec2(x, y), 0).r > 0.0;
  surface = surface || mesh;
  moving = moving || MESH_MOVED && mesh;
  int mode = surface ? TILES_SURFACE + (moving ? 0 : TILES_STILL_BIT) + (mesh ? 0 : TILES_NO_MESH_BIT) : TILES_SKY;
  tiles.list[(mode - 1) * count.x * count.y + atomicAdd(tiles.dispatch[mode - 1].x, 1u)] = uint(t);
}

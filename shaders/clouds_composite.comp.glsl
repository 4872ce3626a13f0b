#version 460
#extension GL_GOOGLE_include_directive : require
// Clouds below clouds.scale 1, second half: every output pixel of the volumes' rectangle takes the
// clouds' grid bilinearly from the grid pixels whose rays ended where its own does (view depths
// within 2 %, or both beyond the volumes), so a cloud never fogs a surface in front of it nor leaks
// past a silhouette; a pixel that none matches (a surface inside a cloud at an edge) is listed for
// clouds_fallback.comp.glsl, which marches its own ray (here, a loop that only such pixels ran
// would still cost every group a masked turn of the march). In front of every box: exactly no cloud.
#include "shared/bindings.h"
layout(set = 0, binding = BINDING_FRAME, std140) uniform FrameBlock { FrameUniforms frame; };
layout(local_size_x = COMPUTE_GROUP_X, local_size_y = COMPUTE_GROUP_Y) in;
#include "lib/camera.glsl"
layout(constant_id = 0) const bool CLOUD_LIGHT_MAP = false;  // (the interactive configuration: its light maps)
#include "lib/clouds.glsl"
#ifdef CLOUD_NANOVDB_LIB  // (the build's second variant: clouds.layout nanovdb)
#include "lib/cloud_nanovdb.glsl"
#endif
#include "lib/cloud_dispatch.glsl"

layout(set = 0, binding = BINDING_DEPTH) uniform sampler2D depthTex;
layout(set = 0, binding = BINDING_HDR, rgba16f) uniform image2D lit;
layout(set = 0, binding = BINDING_TRANSMITTANCE, r32f) uniform image2D transmittanceOut;
layout(set = 0, binding = BINDING_CLOUD_GRID_SAMPLED) uniform sampler2D gridLight;       // (linear)
layout(set = 0, binding = BINDING_CLOUD_GRID_DEPTH_SAMPLED) uniform sampler2D gridDepth;  // (nearest)
#include "lib/cloud_fallback.glsl"

void main() {
  if (any(greaterThanEqual(ivec2(gl_GlobalInvocationID.xy), dispatch.rect.zw))) return;
  ivec2 px = dispatch.rect.xy + ivec2(gl_GlobalInvocationID.xy);
  int k = dispatch.which.y;
  vec3 ray = pixelRay(vec2(px));
  float len = length(ray);
  vec3 dir = ray / len, eye = frame.cameraPosition.xyz;
  float depth = linearDepth(texelFetch(depthTex, px, 0).r);
  vec3 span = cloudsSpan(eye, dir);
  vec2 seg = span.xy / len;  // as view depths
  CloudLight r = CloudLight(vec3(0.0), 1.0);
  if (span.z > 0.0 && depth > seg.x) {
    // The four grid pixels around this one, g0 to g0 + 1, with bilinear weights f; at the grid's
    // edges the pair moved inside it with all the weight on the edge's pixel (the clamp).
    ivec2 gridSize = (ivec2(frame.resolution.xy) + k - 1) / k;
    vec2 at = (vec2(px) - 0.5 * float(k - 1)) / float(k);
    ivec2 g0 = ivec2(floor(at));
    vec2 f = at - vec2(g0);
    bvec2 low = lessThan(g0, ivec2(0)), high = greaterThanEqual(g0 + 1, gridSize);
    f = mix(mix(f, vec2(0.0), low), vec2(1.0), high);
    g0 = clamp(g0, ivec2(0), max(gridSize - 2, ivec2(0)));
    vec2 texel = 1.0 / vec2(textureSize(gridDepth, 0));
    // Their view depths in one gather: (g0.x, g0.y + 1), (g0.x + 1, g0.y + 1), (g0.x + 1, g0.y), g0.
    vec4 d = textureGather(gridDepth, vec2(g0 + 1) * texel, 0);
    bvec4 same = bvec4(uvec4(lessThanEqual(abs(d - depth), vec4(0.02 * depth))) | uvec4(greaterThanEqual(min(d, vec4(depth)), vec4(seg.y))));
    if (all(same)) {
      vec4 v = texture(gridLight, (vec2(g0) + 0.5 + f) * texel);  // (the four, bilinear: one lookup)
      r = CloudLight(v.rgb, v.a);
    } else {
      vec4 w = vec4((1.0 - f.x) * f.y, f.x * f.y, f.x * (1.0 - f.y), (1.0 - f.x) * (1.0 - f.y)) * vec4(same) + 1e-4 * vec4(same);
      float weight = w.x + w.y + w.z + w.w;
      vec4 sum = w.x * texelFetch(gridLight, g0 + ivec2(0, 1), 0) + w.y * texelFetch(gridLight, g0 + ivec2(1, 1), 0) +
                 w.z * texelFetch(gridLight, g0 + ivec2(1, 0), 0) + w.w * texelFetch(gridLight, g0, 0);
      r = CloudLight(sum.rgb / max(weight, 1e-30), sum.a / max(weight, 1e-30));
      if (weight == 0.0) {  // none alike: this pixel's own ray, later
        uint i = atomicAdd(fallback.count, 1u);
        fallback.pixels[i] = uint(px.x) | uint(px.y) << 16;
        atomicMax(fallback.groups.x, i / 64u + 1u);
        return;
      }
    }
  }
  // No cloud here (most of a volume's rectangle, around its puffs): the pixel is left as it is, its
  // transmittance as cleared, 1. (A whole group that skips skips its image reads and writes, which
  // on llvmpipe cost more than the arithmetic above.)
  if (r.transmittance > 0.9999 && max(r.inscattered.r, max(r.inscattered.g, r.inscattered.b)) < 1e-6) return;
  vec4 color = imageLoad(lit, px);
  imageStore(lit, px, vec4(color.rgb * r.transmittance + r.inscattered, color.a));
  imageStore(transmittanceOut, px, vec4(r.transmittance));
}

#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_ARB_gpu_shader_int64 : require
#extension GL_EXT_shader_atomic_int64 : require
// Splat mode's splat: each point's disc (its centre, normal and radius: the surface's part of its
// cell) drawn into the visibility buffer over its projected footprint, each covered pixel's depth
// where the pixel's ray meets the disc's plane, kept with 64-bit atomicMin of (view depth bits,
// point index): the nearest point wins, whatever order the points come in. Depth-tested against the
// raster depth: the composite of DESIGN.md, per output pixel.
#include "shared/bindings.h"
layout(set = 0, binding = BINDING_FRAME, std140) uniform FrameBlock { FrameUniforms frame; };
#include "lib/camera.glsl"
layout(local_size_x = SPLAT_GROUP) in;
layout(set = 0, binding = BINDING_RASTER_DEPTH) uniform sampler2D rasterDepth;
layout(std430, set = 0, binding = BINDING_SPLAT_COUNTERS) readonly buffer Counters { SplatCounters counters; };
layout(std430, set = 0, binding = BINDING_SPLAT_POINTS) readonly buffer Points { vec4 points[]; };
layout(std430, set = 0, binding = BINDING_SPLAT_VISIBILITY) buffer Visibility { uint64_t visibility[]; };
layout(push_constant) uniform Splat { int budget; } pc;

const int MAX_FOOTPRINT = 8;  // pixels from the centre: a nearer point is clipped to it (a point per pixel needs 1)

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= min(counters.points, uint(pc.budget))) return;
  vec4 pr = points[2 * i], nm = points[2 * i + 1];
  vec3 q = pr.xyz - frame.cameraPosition.xyz, n = nm.xyz;
  float z = dot(q, frame.cameraForward.xyz);
  // Behind the near plane, or facing away: an SDF surface is a solid's boundary, whose side that
  // faces the camera is nearer. (Discs just past a silhouette still cover it: kept up to a cosine of 0.3.)
  if (z <= frame.cameraUp.w || dot(n, q) > 0.3 * length(q)) return;
  vec4 clip = frame.viewProjRel * vec4(q, 1.0);
  vec2 centre = (clip.xy / clip.w * 0.5 + 0.5) * frame.resolution.xy - 0.5;  // pixel coordinates (pixel centres at integers)
  // The disc's footprint: its radius in pixels, foreshortened along each screen axis by how far
  // the normal leans toward it (an edge-on disc is a line).
  float radius = pr.w / (z * frame.march.w);
  vec2 lean = vec2(dot(n, frame.cameraRight.xyz), dot(n, frame.cameraUp.xyz));
  ivec2 reach = min(ivec2(ceil(radius * sqrt(max(1.0 - lean * lean, 0.0)) + 0.5)), ivec2(MAX_FOOTPRINT));
  ivec2 c = ivec2(round(centre)), size = ivec2(frame.resolution.xy);
  float qn = dot(q, n);
  for (int dy = -reach.y; dy <= reach.y; ++dy)
    for (int dx = -reach.x; dx <= reach.x; ++dx) {
      ivec2 px = c + ivec2(dx, dy);
      if (any(lessThan(px, ivec2(0))) || any(greaterThanEqual(px, size))) continue;
      vec3 ray = pixelRay(vec2(px));  // (unit forward part: t is the view depth)
      float rn = dot(ray, n);
      float t = qn / rn;
      vec3 hit = ray * t;
      // The pixel the centre falls in is the point's at any angle (an edge-on disc on a silhouette
      // covers no other); the others where their rays meet the disc.
      bool own = px == c;
      if (own && !(abs(rn) > 1e-4 * length(ray) && dot(hit - q, hit - q) <= pr.w * pr.w)) t = z, hit = q;
      else if (!own && (abs(rn) < 1e-4 * length(ray) || !(t > frame.cameraUp.w) || dot(hit - q, hit - q) > pr.w * pr.w)) continue;
      if (reversedDepth(t) < texelFetch(rasterDepth, px, 0).r) continue;  // behind a mesh
      uint64_t key = (uint64_t(floatBitsToUint(t)) << 32) | uint64_t(i);
      atomicMin(visibility[px.y * size.x + px.x], key);
    }
}

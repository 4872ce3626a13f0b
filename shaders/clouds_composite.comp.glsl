#version 460
#extension GL_GOOGLE_include_directive : require
// Clouds below render scale 1, second half: every output pixel of the volume's rectangle takes the
// clouds' grid bilinearly from the grid pixels whose rays ended where its own does (view depths
// within 2 %, or both beyond the volume), so a cloud never fogs a surface in front of it nor leaks
// past a silhouette; a pixel that none matches (a surface inside the cloud at an edge) marches its
// own ray. In front of the volume's box: exactly no cloud.
#include "shared/bindings.h"
layout(set = 0, binding = BINDING_FRAME, std140) uniform FrameBlock { FrameUniforms frame; };
layout(local_size_x = COMPUTE_GROUP_X, local_size_y = COMPUTE_GROUP_Y) in;
#include "lib/camera.glsl"
layout(constant_id = 0) const bool CLOUD_LIGHT_MAP = false;  // (the interactive configuration: its light maps)
#include "lib/clouds.glsl"
#include "lib/cloud_dispatch.glsl"

layout(set = 0, binding = BINDING_DEPTH) uniform sampler2D depthTex;
layout(set = 0, binding = BINDING_HDR, rgba16f) uniform image2D lit;
layout(set = 0, binding = BINDING_TRANSMITTANCE, r32f) uniform image2D transmittanceOut;
layout(set = 0, binding = BINDING_CLOUD_READS, r32f) uniform image2D readsOut;
layout(set = 0, binding = BINDING_CLOUD_GRID, rgba16f) uniform readonly image2D gridLight;
layout(set = 0, binding = BINDING_CLOUD_GRID_DEPTH, r32f) uniform readonly image2D gridDepth;

void main() {
  if (any(greaterThanEqual(ivec2(gl_GlobalInvocationID.xy), dispatch.rect.zw))) return;
  ivec2 px = dispatch.rect.xy + ivec2(gl_GlobalInvocationID.xy);
  int k = dispatch.which.y;
  Cloud c = cloud(dispatch.which.x);
  vec3 ray = pixelRay(vec2(px));
  float len = length(ray);
  vec3 dir = ray / len, eye = frame.cameraPosition.xyz;
  float depth = linearDepth(texelFetch(depthTex, px, 0).r);
  vec2 seg = cloudSegment(c, eye, dir) / len;  // as view depths
  CloudLight r = CloudLight(vec3(0.0), 1.0);
  if (seg.y > max(seg.x, 0.0) && depth > seg.x) {
    vec2 at = (vec2(px) - 0.5 * float(k - 1)) / float(k);
    ivec2 g0 = ivec2(floor(at));
    vec2 f = at - vec2(g0);
    ivec2 gridSize = (ivec2(frame.resolution.xy) + k - 1) / k;
    vec4 sum = vec4(0.0);
    float weight = 0.0;
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i) {
        ivec2 g = clamp(g0 + ivec2(i, j), ivec2(0), gridSize - 1);
        float d = imageLoad(gridDepth, g).r;
        bool same = abs(d - depth) <= 0.02 * depth || min(d, depth) >= seg.y;
        float w = (i == 1 ? f.x : 1.0 - f.x) * (j == 1 ? f.y : 1.0 - f.y) * (same ? 1.0 : 0.0) + (same ? 1e-4 : 0.0);
        sum += w * imageLoad(gridLight, g);
        weight += w;
      }
    if (weight > 0.0) r = CloudLight(sum.rgb / weight, sum.a / weight);
    // None alike: this pixel's own ray (a loop that only such pixels' groups run).
    for (int n = 0; n < (weight > 0.0 ? 0 : 1); ++n) r = marchCloud(c, eye, dir, depth * len, 0.5);
  }
  vec4 color = imageLoad(lit, px);
  imageStore(lit, px, vec4(color.rgb * r.transmittance + r.inscattered, color.a));
  imageStore(transmittanceOut, px, vec4(imageLoad(transmittanceOut, px).r * r.transmittance));
  imageStore(readsOut, px, vec4(imageLoad(readsOut, px).r + float(cloudReads)));
}

#version 460
#extension GL_GOOGLE_include_directive : require
// glTF point clouds, the resolve (render/mesh_points.h): a pixel takes the nearest of the points
// splatted into it and its neighbours (mesh_points_splat.comp.glsl) whose disc, mesh.point_size
// pixels across, covers its centre, and writes it into the mesh G-buffer and raster depth as a
// mesh's pixel (layer 1), depth-tested against the triangle meshes. The SDF pass that follows
// composites with it as with any mesh, in march and splat mode alike.
#include "shared/bindings.h"
layout(set = 0, binding = BINDING_FRAME, std140) uniform FrameBlock { FrameUniforms frame; };
#include "lib/camera.glsl"
layout(set = 0, binding = BINDING_MESH_POINTS) uniform samplerBuffer records;
layout(set = 0, binding = BINDING_MESH_POINT_VISIBILITY) uniform usamplerBuffer visibility;
layout(push_constant) uniform Points { int count; float size; } pc;  // size: the disc's diameter, pixels
layout(location = 0) out vec4 outAlbedo;
layout(location = 1) out vec4 outNormal;
layout(location = 2) out vec4 outEmissive;
layout(location = 3) out vec4 outAux;
layout(location = 4) out float outRasterDepth;

void main() {
  ivec2 px = ivec2(gl_FragCoord.xy), size = ivec2(frame.resolution.xy);
  const int REACH = 2;  // (mesh.point_size is at most 5 pixels)
  float radius = 0.5 * pc.size, nearest = 3.4e38;
  int best = -1;
  for (int dy = -REACH; dy <= REACH; ++dy)
    for (int dx = -REACH; dx <= REACH; ++dx) {
      ivec2 q = px + ivec2(dx, dy);
      if (any(lessThan(q, ivec2(0))) || any(greaterThanEqual(q, size))) continue;
      uvec2 key = texelFetch(visibility, q.y * size.x + q.x).xy;
      if (key.y == 0xffffffffu) continue;
      float z = uintBitsToFloat(key.y);
      if (z >= nearest) continue;
      // Where the point's centre projects, against this pixel's centre.
      vec4 clip = frame.viewProjRel * vec4(texelFetch(records, 4 * int(key.x)).xyz - frame.cameraPosition.xyz, 1.0);
      vec2 at = (clip.xy / clip.w * 0.5 + 0.5) * frame.resolution.xy, off = at - (vec2(px) + 0.5);
      if (dot(off, off) > radius * radius) continue;
      nearest = z, best = int(key.x);
    }
  if (best < 0) discard;
  vec4 at = texelFetch(records, 4 * best);
  outAlbedo = texelFetch(records, 4 * best + 2);
  outNormal = texelFetch(records, 4 * best + 1);
  outEmissive = texelFetch(records, 4 * best + 3);
  outAux = vec4(LAYER_MESH, 0.0, 0.0, at.w);
  float depth = reversedDepth(dot(at.xyz - frame.cameraPosition.xyz, frame.cameraForward.xyz));  // (the key's depth is rounded)
  outRasterDepth = depth;
  gl_FragDepth = depth;
}

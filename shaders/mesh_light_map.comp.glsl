#version 460
#extension GL_GOOGLE_include_directive : require
// A mesh instance's light map toward one light (render/mesh_light_maps.cpp): at each point of a
// lattice over its field's box, the closest approach of its field along the way to the light that
// sets the soft shadow there (lib/march.glsl's penumbra, as the lighting's shadow rays march it),
// so that a shadow ray's part in the mesh is one lookup (lib/mesh_field.glsl). Two steps (push
// constant `phase`): 0 marches every lattice point into the scratch buffer (approach and distance,
// encoded); 1 packs each point with its +x, +y and +xy neighbours into one texel of the map (two
// fetches a trilinear lookup, as the bricks are read).
#include "shared/bindings.h"
layout(set = 0, binding = BINDING_FRAME, std140) uniform FrameBlock { FrameUniforms frame; };
layout(local_size_x = 64) in;
// This pass marches one mesh's field and never the SDF map (meshField is true at every march).
float map(vec3 p) { return 1e30; }
#define MESH_FIELDS
#define MESH_INSTANCES 0
#include "lib/mesh_field.glsl"
#include "lib/march.glsl"
#include "lib/lights.glsl"
#include "lib/lattice.glsl"

layout(set = 0, binding = BINDING_MESH_LIGHT_SCRATCH, std430) buffer Scratch { vec2 lattice[]; };
layout(set = 0, binding = BINDING_MESH_LIGHT_OUT, std430) writeonly buffer Map { uvec2 lightMap[]; };
layout(push_constant) uniform LightMapPass {
  ivec4 which;  // the instance, the light, the map's first texel, lattice points
  ivec4 phase;  // x: 0 march, 1 pack
} pass;

void main() {
  int i = int(gl_GlobalInvocationID.x);
  if (i >= pass.which.w) return;
  int instance = pass.which.x;
  MeshInstance m = meshInstance(instance);
  float spacing = texelFetch(meshInstances, meshInstanceRecord(instance) + 9).x;
  ivec3 n = ivec3(m.field.cells.xyz * (8.0 / spacing)) + 1;
  ivec3 at = ivec3(i % n.x, (i / n.x) % n.y, i / (n.x * n.y));
  if (pass.phase.x == 0) {
    vec3 q = m.field.box.xyz + vec3(at) * (m.field.box.w * spacing);
    mat3 rowsT = mat3(m.row0.xyz, m.row1.xyz, m.row2.xyz);  // (the world-to-local rows as columns)
    vec3 p = inverse(transpose(rowsT)) * (q - vec3(m.row0.w, m.row1.w, m.row2.w));
    vec3 g;
    vec2 d = brickDistance(m.field, q, g) * m.field.first.w;
    vec3 normal = rowsT * g;
    normal /= max(length(normal), 1e-20);
    // A receiver on the surface reads the map a little off it, between lattice points outside and
    // inside. So a point near the surface (the narrow band's inner part, where the gradient is
    // the surface's) stands for the point a voxel out along the gradient (an inside point's
    // darkness would otherwise darken the surface), with the plane through its nearest surface
    // point as the receiver's own (lib/march.glsl: distances no nearer than it do not darken).
    // Farther out no receiver is the mesh: every distance darkens.
    float offset = 1e30;
    float voxel = m.field.box.w * m.field.first.w;
    if (d.y < 1e29 && abs(d.x) < 2.5 * voxel) {
      float outward = max(voxel - d.x, 0.0);
      p += normal * outward;
      offset = d.x + outward;
    }
    LightRay r = lightRay(frame.lights[pass.which.y], p);
    vec3 nearest;
    shadowPenumbra(p, normal, offset, r.dir, 0.0, r.dist, r.k, int(frame.shadow.x), true, instance, false, nearest);
    lattice[i] = meshLightMapEncode(m, nearest.xy);
    return;
  }
  ivec4 k = latticeTexelPoints(at, n);
  vec2 v = lattice[k.x], vx = lattice[k.y], vy = lattice[k.z], vxy = lattice[k.w];
  lightMap[pass.which.z + i] = uvec2(packUnorm4x8(vec4(v.x, vx.x, vy.x, vxy.x)), packUnorm4x8(vec4(v.y, vx.y, vy.y, vxy.y)));
}

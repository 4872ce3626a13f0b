#version 460
#extension GL_GOOGLE_include_directive : require
// A cloud's light map toward one sun (render/cloud_volumes.h): at each point of a lattice over the
// volume's box, the grid's integral (value x metres) toward the sun to the box's exit, so that a
// cloud sample's self-shadow and a surface's shadow under the cloud are one lookup each, not a march.
// Two steps (push constant `phase`): 0 marches every lattice point into the scratch buffer; 1 packs
// each point with its +x, +y and +xy neighbours into one RGBA16F texel of the map (two fetches a
// trilinear lookup, as the bricks are read).
#include "shared/bindings.h"
layout(set = 0, binding = BINDING_FRAME, std140) uniform FrameBlock { FrameUniforms frame; };
layout(local_size_x = 64) in;
const bool CLOUD_LIGHT_MAP = false;  // (this pass marches)
#include "lib/clouds.glsl"
#include "lib/lattice.glsl"

layout(set = 0, binding = BINDING_CLOUD_LIGHT_SCRATCH, std430) buffer Scratch { float lattice[]; };
layout(set = 0, binding = BINDING_CLOUD_LIGHT_OUT, std430) writeonly buffer Map { uvec2 map[]; };
layout(push_constant) uniform LightMapPass {
  vec4 toLight;  // xyz: the unit direction toward the sun (world); w: march steps per index unit
  ivec4 which;   // x: the volume, y: the map's first texel, z: phase, w: lattice points
} pass;

void main() {
  int i = int(gl_GlobalInvocationID.x);
  if (i >= pass.which.w) return;
  Cloud c = cloud(pass.which.x);
  ivec3 n = ivec3(c.lattice.xyz);
  ivec3 at = ivec3(i % n.x, (i / n.x) % n.y, i / (n.x * n.y));
  if (pass.which.z == 0) {
    vec3 q = c.origin.xyz - 0.5 + vec3(at) * c.lattice.w;
    vec3 u = toIndexDir(c, pass.toLight.xyz);
    // Steps of at most 1 / w index units over the chord (a lattice point's chord is at most the box's diagonal).
    vec2 seg = indexSegment(c, q, u);
    float chord = max(seg.y - max(seg.x, 0.0), 0.0) * length(u);
    lattice[i] = indexOpticalDepth(c, q, u, int(ceil(chord * pass.toLight.w)), true);
    return;
  }
  ivec4 k = latticeTexelPoints(at, n);
  map[pass.which.y + i] = uvec2(packHalf2x16(vec2(lattice[k.x], lattice[k.y])), packHalf2x16(vec2(lattice[k.z], lattice[k.w])));
}

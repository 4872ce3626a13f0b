// The meshes' distance fields (render/mesh_fields.h), for the lighting pass's secondary rays.
// Texel 0 of meshInstances: (instance count, largest voxel in world units, 0, 0);
// then MESH_RECORD_TEXELS per instance: world-to-local rows (3), (box min, voxel size), (cells,
// first cell), (first voxel of cell 0, local-to-world scale), (albedo, metallic), (roughness,
// world voxel, 0, 0). compile/brick_volume.cpp's sampleBrickVolume is the CPU mirror.
#ifndef HYBRID_MESH_FIELD_GLSL
#define HYBRID_MESH_FIELD_GLSL

// (A texel buffer: a uniform buffer read at the instance loop's index was slower on llvmpipe.)
layout(set = 0, binding = BINDING_MESH_INSTANCES) uniform samplerBuffer meshInstances;
layout(set = 0, binding = BINDING_MESH_CELLS) uniform samplerBuffer meshCells;
layout(set = 0, binding = BINDING_MESH_BRICKS) uniform samplerBuffer meshBricks;

int meshFieldCount() { return int(texelFetch(meshInstances, 0).x); }
// Secondary rays from a mesh's own surface start this far out: its field is half a voxel off.
float meshFieldSurfaceOffset() { return 2.0 * texelFetch(meshInstances, 0).y; }

// Instance i's distance at p (world, relative to the render origin), in world units: trilinear
// in a brick, the cell's bound plus the way out of the cell in an empty one, and from outside the
// field's box the bound at its nearest point combined with the way there (the surface is inside).
vec2 meshInstanceDistance(int i, vec3 p) {
  int b = 1 + MESH_RECORD_TEXELS * i;
  vec4 p4 = vec4(p, 1.0);
  vec3 q = vec3(dot(texelFetch(meshInstances, b), p4), dot(texelFetch(meshInstances, b + 1), p4),
                dot(texelFetch(meshInstances, b + 2), p4));
  vec4 box = texelFetch(meshInstances, b + 3);    // min corner, voxel size
  vec4 cells = texelFetch(meshInstances, b + 4);  // dims, first cell
  vec4 first = texelFetch(meshInstances, b + 5);  // first voxel of cell 0, scale to world
  float voxel = box.w;
  vec3 boxMax = box.xyz + cells.xyz * (8.0 * voxel);
  vec3 qc = clamp(q, box.xyz, boxMax);
  vec3 u = qc / voxel;
  vec3 c = clamp(floor((u + 0.5 - first.xyz) / 8.0), vec3(0.0), cells.xyz - 1.0);
  ivec3 ci = ivec3(c), dims = ivec3(cells.xyz);
  vec2 entry = texelFetch(meshCells, int(cells.w) + ci.x + dims.x * (ci.y + dims.y * ci.z)).xy;
  // The brick's sample is taken either way (llvmpipe runs both sides of a branch): trilinear by
  // hand from eight texel-buffer fetches, several times cheaper there than a 3D texture's filter.
  vec3 inCell = u - (first.xyz + c * 8.0);  // voxels from the cell's first voxel centre
  vec3 f = clamp(inCell + 1.0, vec3(0.0), vec3(float(MESH_BRICK_STORED) - 1.001));
  ivec3 i0 = ivec3(f);
  vec3 t = f - vec3(i0);
  const int S = MESH_BRICK_STORED;
  int at = max(int(entry.x), 0) * S * S * S + (i0.z * S + i0.y) * S + i0.x;
  float c00 = mix(texelFetch(meshBricks, at).r, texelFetch(meshBricks, at + 1).r, t.x);
  float c10 = mix(texelFetch(meshBricks, at + S).r, texelFetch(meshBricks, at + S + 1).r, t.x);
  float c01 = mix(texelFetch(meshBricks, at + S * S).r, texelFetch(meshBricks, at + S * S + 1).r, t.x);
  float c11 = mix(texelFetch(meshBricks, at + S * S + S).r, texelFetch(meshBricks, at + S * S + S + 1).r, t.x);
  float sampled = mix(mix(c00, c10, t.y), mix(c01, c11, t.y), t.z) * voxel;
  // An empty cell: its bound plus the way out of the cell, where any path to a brick leaves it.
  vec3 toFaces = min(inCell + 0.5, 7.5 - inCell) * voxel;
  float leave = max(min(toFaces.x, min(toFaces.y, toFaces.z)), 0.0);
  float d = entry.x >= 0.0 ? sampled : entry.y + sign(entry.y) * leave;
  vec3 outside = q - qc;
  float o2 = dot(outside, outside);
  d = o2 > 0.0 ? sqrt(o2 + max(d, 0.0) * max(d, 0.0)) : d;
  // Second: the distance as an estimate, for soft shadows' penumbrae. Only the narrow band's values
  // are one; a bound (empty cell, outside the box) would darken a penumbra far from the mesh.
  return vec2(d, entry.x >= 0.0 && o2 == 0.0 ? d : 1e30) * first.w;
}

// The nearest instance: its distance (a bound), which it is (-1: none), and the distance as an
// estimate (see meshInstanceDistance).
vec3 meshFieldNearest(vec3 p) {
  vec3 best = vec3(1e30, -1.0, 1e30);
  int n = meshFieldCount();
  for (int i = 0; i < n; ++i) {
    vec2 d = meshInstanceDistance(i, p);
    if (d.x < best.x) best.xy = vec2(d.x, float(i));
    best.z = min(best.z, d.y);
  }
  return best;
}

// What the lighting pass's rays march: the SDF map and the meshes alike; and for soft shadows,
// with the distance as an estimate beside it.
float sceneDistance(vec3 p) { return min(map(p), meshFieldNearest(p).x); }
vec2 sceneShadowDistance(vec3 p) {
  float m = map(p);
  vec3 mesh = meshFieldNearest(p);
  return vec2(min(m, mesh.x), min(m, mesh.z));
}
#define SCENE_DISTANCE sceneDistance
#define SCENE_SHADOW_DISTANCE sceneShadowDistance

#endif

// Distance fields in the sparse brick format (render/mesh_fields.h, compile/brick_volume.h; the
// CPU mirror is sampleBrickVolume): the records, cells and bricks of every mesh field, for the
// SDF tree's mesh shapes and (lib/mesh_field.glsl) the lighting pass's view of the meshes.
// Texel 0 of meshInstances: (instances, largest voxel of an instance in world units, first
// instance record, 0); then MESH_RECORD_TEXELS per record, the mesh shapes' first, then the
// instances': world-to-local rows (3), (box min, voxel size), (cells, first cell), (first voxel of
// cell 0, local-to-world scale), (albedo, metallic), (roughness, world voxel, 0, 0). (The header
// and the instances' bounding spheres are in the frame uniforms too: FrameUniforms::meshFields.)
#ifndef HYBRID_BRICK_FIELD_GLSL
#define HYBRID_BRICK_FIELD_GLSL

// (A texel buffer: a uniform buffer read at the instance loop's index was slower on llvmpipe.)
layout(set = 0, binding = BINDING_MESH_INSTANCES) uniform samplerBuffer meshInstances;
layout(set = 0, binding = BINDING_MESH_CELLS) uniform samplerBuffer meshCells;
layout(set = 0, binding = BINDING_MESH_BRICKS) uniform samplerBuffer meshBricks;

// Record b's field at local point q, in local units: trilinear in a brick, the cell's bound plus
// the way out of the cell in an empty one, and from outside the field's box the bound at its
// nearest point combined with the way there (the surface is inside). Second: the distance as an
// estimate, for soft shadows' penumbrae: only the narrow band's values are one; a bound (empty
// cell, outside the box) would darken a penumbra far from the mesh.
vec2 brickFieldDistance(int b, vec3 q) {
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
  return vec2(d, entry.x >= 0.0 && o2 == 0.0 ? d : 1e30);
}

// Mesh shape k of the SDF tree (its node's transform already applied to q).
float meshOperandDistance(vec3 q, int k) { return brickFieldDistance(1 + MESH_RECORD_TEXELS * k, q).x; }

#endif

// Distance fields in the sparse brick format (render/mesh_fields.h, compile/brick_volume.h; the
// CPU mirror is sampleBrickVolume): the records, cells and bricks of every mesh field, for the
// SDF tree's mesh shapes and (lib/mesh_field.glsl) the lighting pass's view of the meshes.
// Texel 0 of meshInstances: (instances, largest voxel of an instance in world units, first
// instance record, 0); then MESH_RECORD_TEXELS per record, the mesh shapes' first, then the
// instances': world-to-local rows (3), (box min, voxel size), (cells, first cell), (first voxel of
// cell 0, local-to-world scale), (albedo, metallic), (roughness, world voxel, 0, 0), (the box's
// bounding sphere in the world: centre relative to the render origin, radius). (The header is in
// the frame uniforms too: FrameUniforms::meshFields.)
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
// (A record's field fetched once: the lighting pass marches one instance at a time.)
struct BrickField {
  vec4 box;    // min corner, voxel size
  vec4 cells;  // dims, first cell
  vec4 first;  // first voxel of cell 0, scale to world
};
BrickField brickField(int b) {
  return BrickField(texelFetch(meshInstances, b + 3), texelFetch(meshInstances, b + 4), texelFetch(meshInstances, b + 5));
}
vec3 brickFieldBoxMax(BrickField f) { return f.box.xyz + f.cells.xyz * (8.0 * f.box.w); }

// `gradient`: the trilinear sample's, in voxel units (a brick's; meaningful in the narrow band).
vec2 brickDistance(BrickField field, vec3 q, out vec3 gradient) {
  vec4 box = field.box, cells = field.cells, first = field.first;
  float voxel = box.w;
  vec3 boxMax = box.xyz + cells.xyz * (8.0 * voxel);
  vec3 qc = clamp(q, box.xyz, boxMax);
  vec3 u = qc / voxel;
  vec3 c = clamp(floor((u + 0.5 - first.xyz) / 8.0), vec3(0.0), cells.xyz - 1.0);
  ivec3 ci = ivec3(c), dims = ivec3(cells.xyz);
  vec2 entry = texelFetch(meshCells, int(cells.w) + ci.x + dims.x * (ci.y + dims.y * ci.z)).xy;
  // The brick's sample is taken either way (llvmpipe runs both sides of a branch): trilinear by
  // hand from two texel-buffer fetches of a voxel and its +x, +y, +xy neighbours (at z and z+1),
  // several times cheaper there than a 3D texture's filter.
  vec3 inCell = u - (first.xyz + c * 8.0);  // voxels from the cell's first voxel centre
  vec3 f = clamp(inCell + 1.0, vec3(0.0), vec3(float(MESH_BRICK_STORED) - 1.001));
  ivec3 i0 = ivec3(f);
  vec3 t = f - vec3(i0);
  const int S = MESH_BRICK_STORED;
  int at = max(int(entry.x), 0) * S * S * S + (i0.z * S + i0.y) * S + i0.x;
  vec4 z0 = texelFetch(meshBricks, at), z1 = texelFetch(meshBricks, at + S * S);
  vec4 alongX = mix(vec4(z0.xz, z1.xz), vec4(z0.yw, z1.yw), t.x);  // (y0, y1) at z0, then at z1
  vec2 alongY = mix(alongX.xz, alongX.yw, t.y);
  float sampled = mix(alongY.x, alongY.y, t.z) * voxel;
  vec4 dx = vec4(z0.yw, z1.yw) - vec4(z0.xz, z1.xz);  // along x at (y0, y1) x (z0, z1)
  vec4 dy = vec4(z0.zw, z1.zw) - vec4(z0.xy, z1.xy);  // along y at (x0, x1) x (z0, z1)
  vec2 gx = mix(dx.xz, dx.yw, t.y), gy = mix(dy.xz, dy.yw, t.x);
  gradient = vec3(mix(gx.x, gx.y, t.z), mix(gy.x, gy.y, t.z), alongY.y - alongY.x);
  // An empty cell: its bound plus the way out of the cell, where any path to a brick leaves it.
  vec3 toFaces = min(inCell + 0.5, 7.5 - inCell) * voxel;
  float leave = max(min(toFaces.x, min(toFaces.y, toFaces.z)), 0.0);
  float d = entry.x >= 0.0 ? sampled : entry.y + sign(entry.y) * leave;
  vec3 outside = q - qc;
  float o2 = dot(outside, outside);
  d = o2 > 0.0 ? sqrt(o2 + max(d, 0.0) * max(d, 0.0)) : d;
  return vec2(d, entry.x >= 0.0 && o2 == 0.0 ? d : 1e30);
}
vec2 brickDistance(BrickField field, vec3 q) {
  vec3 unused;
  return brickDistance(field, q, unused);
}
vec2 brickFieldDistance(int b, vec3 q) { return brickDistance(brickField(b), q); }

// Mesh shape k of the SDF tree (its node's transform already applied to q).
float meshOperandDistance(vec3 q, int k) { return brickFieldDistance(1 + MESH_RECORD_TEXELS * k, q).x; }

#endif

// The mesh instances' records (lib/brick_field.glsl holds the format): what the lighting pass's
// rays (lib/mesh_field.glsl) and its tiles (shaders/lighting_tiles.comp.glsl) read of each.
#ifndef HYBRID_MESH_INSTANCES_GLSL
#define HYBRID_MESH_INSTANCES_GLSL
#include "lib/brick_field.glsl"

// Where instance i's record starts (the mesh shapes' come first).
#ifdef MESH_ONE_INSTANCE  // (a lighting tile whose rays reach one instance: MESH_INSTANCES is 1, i is 0)
layout(location = 0) flat in int tileMesh;
int meshInstanceRecord(int i) { return 1 + MESH_RECORD_TEXELS * (int(frame.meshFields.z) + tileMesh + i); }
#else
int meshInstanceRecord(int i) { return 1 + MESH_RECORD_TEXELS * (int(frame.meshFields.z) + i); }
#endif

// Instance i: its record's world-to-local rows and field.
struct MeshInstance {
  vec4 row0, row1, row2;
  BrickField field;
};
MeshInstance meshInstance(int i) {
  int b = meshInstanceRecord(i);
  return MeshInstance(texelFetch(meshInstances, b), texelFetch(meshInstances, b + 1), texelFetch(meshInstances, b + 2),
                      brickField(b));
}

// Where a ray (unit direction) is inside the instance's field box: (entry, exit); entry > exit
// when it misses. The surface is inside the box, so a ray needs the field there only.
// (meshInstanceSegmentLocal: the same for the ray in the instance's space, o + t d.)
vec2 meshInstanceSegmentLocal(MeshInstance m, vec3 o, vec3 d) {
  vec3 inv = 1.0 / mix(d, vec3(1e-20), lessThan(abs(d), vec3(1e-20)));
  vec3 a = (m.field.box.xyz - o) * inv, b = (brickFieldBoxMax(m.field) - o) * inv;
  vec3 lo = min(a, b), hi = max(a, b);
  return vec2(max(max(lo.x, lo.y), lo.z), min(min(hi.x, hi.y), hi.z));
}
vec3 meshInstanceLocal(MeshInstance m, vec3 p) {
  vec4 p4 = vec4(p, 1.0);
  return vec3(dot(m.row0, p4), dot(m.row1, p4), dot(m.row2, p4));
}
vec3 meshInstanceLocalDirection(MeshInstance m, vec3 dir) {  // (t is the same in both spaces)
  return vec3(dot(m.row0.xyz, dir), dot(m.row1.xyz, dir), dot(m.row2.xyz, dir));
}
vec2 meshInstanceSegment(MeshInstance m, vec3 origin, vec3 dir) {
  return meshInstanceSegmentLocal(m, meshInstanceLocal(m, origin), meshInstanceLocalDirection(m, dir));
}

#endif

// SDF pass: sphere-trace each pixel from the near plane and write the G-buffer and the depth, which
// goes through the same projection matrix as the meshes (DESIGN.md's depth contract). In splat
// mode (SPLAT_MODE), the nearest point of the visibility buffer (splat.comp.glsl) instead: where
// the pixel's ray meets its disc, with its normal and material.
// The scene header (bindings, P[], map(), mapMaterial()) is prepended at run time.
#include "lib/camera.glsl"
#include "lib/march.glsl"

layout(set = 0, binding = BINDING_RASTER_DEPTH) uniform sampler2D rasterDepth;
#ifdef CONE_START
layout(set = 0, binding = BINDING_CONE_START) uniform sampler2D coneStart;  // free of surfaces up to it
#endif
#ifdef SAMPLED_PIXELS
// Below render scale 1 this pass writes a grid of its own, one output pixel per block: where the
// mesh is nearer, the mesh G-buffer's values at that pixel (so the composite is the output's).
layout(set = 0, binding = BINDING_GALBEDO) uniform sampler2D meshAlbedo;
layout(set = 0, binding = BINDING_GNORMAL) uniform sampler2D meshNormal;
layout(set = 0, binding = BINDING_GEMISSIVE) uniform sampler2D meshEmissive;
layout(set = 0, binding = BINDING_GAUX) uniform sampler2D meshAux;
#endif

#ifdef SPLAT_MODE
#include "lib/splat.glsl"
// (Texel buffers: gathered, where a storage buffer is read lane by lane on llvmpipe. A 64-bit key
// is read as its two words, little-endian: the point's index, then its depth's bits.)
layout(set = 0, binding = BINDING_SPLAT_POINTS) uniform samplerBuffer points;
layout(set = 0, binding = BINDING_SPLAT_VISIBILITY) uniform usamplerBuffer visibility;

// What a pixel's ray has found of the points' discs so far: the nearest disc it meets, and the
// disc it passes nearest (how far off, in radii squared: the fallback within 1.5 radii, 2 for a
// pixel with no point of its own).
struct SplatFound {
  Hit hit;
  vec4 normal;  // the hit's point's normal and (w) its material and node
  uint seed;    // the hit's point's splatSeed (a stroke's colour varies with it)
  float nearOff, nearT;
  vec4 nearNormal;
  float planeT;  // the nearest neighbour's plane met within splatPixelDepth's reach (a gap's last resort)
  vec4 planeNormal;
};
// Point (centre, normal) against the ray from origin along unit dir, up to tFar, at pixel px.
void meetDisc(inout SplatFound f, vec3 origin, vec3 dir, float tFar, vec4 centre, vec4 normal, uvec2 px) {
  vec3 toCentre = centre.xyz - origin;
  float rn = dot(dir, normal.xyz), t = dot(toCentre, normal.xyz) / rn;  // on the disc's plane
  vec3 off = dir * t - toCentre;
  uint seed = splatSeed(centre.xyz);
#ifdef SPLAT_BRUSH
  float offDisc = splatStroke(off, normal.xyz, centre.w, seed, px);
#else
  float offDisc = dot(off, off) / (centre.w * centre.w);
#endif
  bool facing = abs(rn) > 1e-4 && t > 0.0 && t <= tFar;
  if (facing && offDisc <= 1.0 && t < f.hit.t) f.hit = Hit(true, t, t, 0), f.normal = normal, f.seed = seed;
  if (facing && offDisc < f.nearOff) f.nearOff = offDisc, f.nearT = t, f.nearNormal = normal;
#ifndef SPLAT_BRUSH
  float z = dot(toCentre, frame.cameraForward.xyz);
  float reach = max(4.0 * centre.w, 8.0 * frame.march.w * z) / max(abs(rn), 0.25);
  if (facing && dot(off, off) <= reach * reach && t < f.planeT) f.planeT = t, f.planeNormal = normal;
#endif
}
#endif

layout(location = 0) out vec4 outAlbedo;
layout(location = 1) out vec4 outNormal;
layout(location = 2) out vec4 outEmissive;
layout(location = 3) out vec4 outAux;

void main() {
  ivec2 px = outputPixel(ivec2(gl_FragCoord.xy));
  vec2 pixel = vec2(px);
  vec3 ray = pixelRay(pixel);
  float rayLength = length(ray);
  vec3 dir = ray / rayLength;
  vec3 origin = frame.cameraPosition.xyz;
  // Distances along the unit ray: view depth z is t / rayLength.
  float tNear = frame.cameraUp.w * rayLength;
#ifdef CONE_START
  tNear = max(tNear, texelFetch(coneStart, min(px, ivec2(frame.resolution.xy) - 1) / CONE_TILE, 0).r);
#endif
  float tFar = frame.march.z * rayLength;
  // The mesh depth bounds the march: nothing behind it can show (and the depth test composites).
  float raster = texelFetch(rasterDepth, min(px, ivec2(frame.resolution.xy) - 1), 0).r;
  if (raster > 0.0 && frame.options.x > 0.5) tFar = min(tFar, linearDepth(raster) * rayLength);
  tFar = sceneRayEnd(origin, dir, tFar);
  float epsPerMetre = frame.march.y * frame.march.w;  // the pixel footprint's (normals)
#ifdef SPLAT_MODE
  // The nearest of this pixel's point (splat.comp.glsl: the nearest whose centre fell in the pixel,
  // its tangent plane met by the pixel's ray) and the discs of its eight neighbours' points that the ray
  // meets, up to the raster depth. None: the neighbour's disc that comes nearest the ray, its plane
  // extended to the ray (a gap between points is no hole), within 1.5 times its radius (twice drew
  // the sky seen through a CSG cut as surface, two pixels past its silhouette), or twice where the
  // pixel has no point of its own: on a floor seen edge-on the pixels below keep their nearest
  // centres, at their near edges (csg.json's holes 0.29 -> 0.16 %, 36.6 -> 36.8 dB against march;
  // the CSG cut's silhouette as it was).
  ivec2 size = ivec2(frame.resolution.xy);
  // A neighbour's disc matters only where it is nearer than this pixel's point by more than about
  // a point's cell, and nearer than this point's tangent plane at the neighbour's ray (a
  // silhouette, a crease): elsewhere its plane and this pixel's are the same surface's (on a floor
  // seen at a grazing angle, the next row down is far nearer), and only this pixel's point is
  // read. Where this pixel has none (a gap between points), its nearest neighbour's stands in for
  // it, and every neighbour counts only where that one's disc misses the ray.
  uvec2 own = all(lessThan(px, size)) ? texelFetch(visibility, px.y * size.x + px.x).xy : uvec2(0xffffffffu);
  bool hasOwn = own.y != 0xffffffffu;
  float reach = hasOwn ? 1.5 : 2.0;  // (of the nearest disc's radius)
  SplatFound found = SplatFound(Hit(false, tFar, tFar, 0), vec4(0.0), 0u, reach * reach, tFar, vec4(0.0), 3.4e38, vec4(0.0));
#ifdef SPLAT_BRUSH
  // (Strokes overlap one another on purpose: every neighbour's counts, two pixels out.)
  const int REACH = 2;
#else
  const int REACH = 1;
#endif
  const int SIDE = 2 * REACH + 1, OWN = SIDE * SIDE / 2;
  // The neighbours' keys (a loop of constant length: unrolled), and the nearest of them.
  uvec2 keys[SIDE * SIDE];
  uvec2 stand = own;
  int standK = OWN;
  for (int k = 0; k < SIDE * SIDE; ++k) {
    ivec2 q = px + ivec2(k % SIDE - REACH, k / SIDE - REACH);
    bool inside = k != OWN && all(greaterThanEqual(q, ivec2(0))) && all(lessThan(q, size));
    keys[k] = k == OWN ? own : inside ? texelFetch(visibility, q.y * size.x + q.x).xy : uvec2(0xffffffffu);
    bool nearest = !hasOwn && keys[k].y != 0xffffffffu && (stand.y == 0xffffffffu || uintBitsToFloat(keys[k].y) < uintBitsToFloat(stand.y));
    stand = nearest ? keys[k] : stand, standK = nearest ? k : standK;
  }
  bool hasStand = stand.y != 0xffffffffu;
  float standDepth = hasStand ? uintBitsToFloat(stand.y) : 3.4e38;
  vec4 standCentre = texelFetch(points, 2 * int(hasStand ? stand.x : 0u)), standNormal = texelFetch(points, 2 * int(hasStand ? stand.x : 0u) + 1);
  vec3 toStand = standCentre.xyz - origin;
  found.seed = hasStand ? splatSeed(standCentre.xyz) : 0u;  // (a fallback's stroke takes its colour)
  float ownDepth = splatPixelDepth(toStand, standNormal.xyz, standCentre.w, ray, standDepth);
  if (hasOwn && ownDepth * rayLength <= tFar) {  // (the point's plane's view depth, along the unit ray)
    float t = ownDepth * rayLength;
    found = SplatFound(Hit(true, t, t, 0), standNormal, splatSeed(standCentre.xyz), 0.0, t, standNormal, 3.4e38, vec4(0.0));
  }
  if (!hasOwn && hasStand) meetDisc(found, origin, dir, tFar, standCentre, standNormal, uvec2(px));  // (as a neighbour's)
#ifdef SPLAT_BRUSH
  float nearer = 3.4e38;
#else
  float nearer = standDepth * (1.0 - 2.0 * frame.march.w);
#endif
  // Which neighbours count; then a loop over those alone, their points read there: a group of
  // pixels inside a surface reads its own points and takes one turn of it, not nine (on llvmpipe
  // a branch skips nothing; a loop takes turns until every pixel of its group is done, and at
  // least one).
  uint counted = 0u;
#ifndef SPLAT_BRUSH
  // The stand-in's plane at a neighbour's ray (whose forward part is 1): its view depth is
  // a / rn, rn affine in the pixel. A neighbour nearer than the plane by two footprints has
  // depth |rn| < |a| (1 - 2 footprints) where a rn > 0 (compared so, with no division or root in
  // the loop; a plane nearly along the ray, or behind it, counts every neighbour).
  float a = dot(toStand, standNormal.xyz), rn0 = dot(ray, standNormal.xyz), aNear = abs(a) * (1.0 - 2.0 * frame.march.w);
  float rnX = dot(pixelRay(pixel + vec2(1.0, 0.0)) - ray, standNormal.xyz), rnY = dot(pixelRay(pixel + vec2(0.0, 1.0)) - ray, standNormal.xyz);
  float edgeOn = 1e-6 * dot(ray, ray);
#endif
  for (int k = 0; k < SIDE * SIDE; ++k) {
    float depthQ = uintBitsToFloat(keys[k].y);
    bool valid = k != OWN && k != standK && keys[k].y != 0xffffffffu;
    bool counts = valid && depthQ < nearer;
#ifndef SPLAT_BRUSH
    float rn = rn0 + float(k % SIDE - REACH) * rnX + float(k / SIDE - REACH) * rnY;
    counts = counts && (rn * rn < edgeOn || !(a * rn > 0.0) || depthQ * abs(rn) < aNear);
#endif
    counts = counts || valid && !hasOwn && !found.hit.hit;  // (a gap the stand-in does not cover: every one)
    counted |= counts ? 1u << k : 0u;
  }
  for (; counted != 0u; counted &= counted - 1u) {
    int k = findLSB(counted);
    int point = int(keys[k].x);
    meetDisc(found, origin, dir, tFar, texelFetch(points, 2 * point), texelFetch(points, 2 * point + 1), uvec2(px));
    if ((counted & (counted - 1u)) == 0u) break;  // (the loop's test, a turn early: lib/march.glsl)
  }
  if (!found.hit.hit && found.nearOff < reach * reach) found.hit = Hit(true, found.nearT, found.nearT, 0), found.normal = found.nearNormal;
#ifndef SPLAT_BRUSH
  // A gap that no disc reaches, between two of its neighbours' points (on opposite sides): the
  // nearest neighbour's plane that its ray meets within splatPixelDepth's reach, as a pixel's own
  // point's plane is met. On a floor seen at a grazing angle, where the lattice's columns of cells
  // run along the view (toward the image's centre, and along its diagonals), a pixel between two
  // columns has no point of its own, and its neighbours' points are the nearest of theirs, metres
  // nearer than its ray's floor (7 to 18 radii): the default scene had 87 such holes behind the
  // sphere, 6 with this (csg.json 277 -> 21, domain.json 267 -> 26, fractals.json 276 -> 21;
  // 0.1-0.2 dB nearer march). (Without the opposite sides' test, 2, 2, 0 and 2 holes, but 9 and
  // 25 pixels past the default scene's and the fractals' silhouettes.)
  bool flanked = false;
  for (int k = 0; k < OWN; ++k) flanked = flanked || keys[k].y != 0xffffffffu && keys[SIDE * SIDE - 1 - k].y != 0xffffffffu;
  if (!found.hit.hit && !hasOwn && flanked && found.planeT < tFar) found.hit = Hit(true, found.planeT, found.planeT, 0), found.normal = found.planeNormal;
#endif
  Hit h = found.hit;
  vec4 splatNormal = found.normal;
  uint splatPoint = found.seed;
#else
  Hit h = march(origin, dir, tNear, tFar, int(frame.march.x), frame.tracer.x, frame.tracer.y, frame.tracer.z);
#endif

  // Through the same projection as the meshes (a hit at the far plane rounds to depth 0: a miss).
  vec4 clip = frame.viewProjRel * vec4(dir * h.t, 1.0);
  float depth = clip.z / clip.w;
#ifdef SAMPLED_PIXELS
  if (px.x >= int(frame.resolution.x) || px.y >= int(frame.resolution.y)) h.hit = false;
  if (raster > 0.0 && !(h.hit && depth >= raster)) {  // the depth test's answer: the mesh
    outAlbedo = texelFetch(meshAlbedo, px, 0);
    outNormal = texelFetch(meshNormal, px, 0);
    outEmissive = texelFetch(meshEmissive, px, 0);
    outAux = texelFetch(meshAux, px, 0);
    gl_FragDepth = raster;
    return;
  }
#endif
  if (!h.hit || !(depth > 0.0)) {  // depth 0 fails the test where a mesh is: the mesh's G-buffer stays
    outAlbedo = vec4(0.0);
    outNormal = vec4(0.0);
    outEmissive = vec4(0.0);
    outAux = vec4(LAYER_SKY, float(h.steps), float(sdfEvals), -1.0);
    gl_FragDepth = 0.0;  // reversed Z: the far plane
    return;
  }
#ifdef SPLAT_MODE
  vec3 n = splatNormal.xyz;
  vec3 s = vec3(0.0, floor(splatNormal.w / 1024.0), mod(splatNormal.w, 1024.0) - 1.0);  // (material, node)
  const float layer = LAYER_SPLAT;
#else
  vec3 p = origin + dir * h.t;
  vec3 n = sdfNormal(origin + dir * h.tStop, max(0.5 * epsPerMetre * h.t, 1e-5));
  vec3 s = mapSurface(p);  // (its material, and its top-level node for per-object motion)
  const float layer = LAYER_SDF;
#endif
  int m = int(s.y);
  vec4 colorMetallic = MATERIAL(3 * m);
  vec4 emissiveRoughness = MATERIAL(3 * m + 1);
#ifdef SPLAT_BRUSH
  colorMetallic.rgb *= splatStrokeTint(splatPoint);
#endif
  outAlbedo = colorMetallic;
  outNormal = vec4(n, emissiveRoughness.w);
  outEmissive = vec4(emissiveRoughness.rgb, 1.0 - float(h.steps) / frame.march.x);
  outAux = vec4(layer, float(h.steps), float(sdfEvals), s.z);
  gl_FragDepth = depth;
}

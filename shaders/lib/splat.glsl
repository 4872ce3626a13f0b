// Splat mode's points as the splat and its resolve see them (shaders/splat.comp.glsl, sdf.frag.glsl).
#ifndef HYBRID_SPLAT_GLSL
#define HYBRID_SPLAT_GLSL

uint splatHash(uint x) {  // (Wellons' lowbias32)
  x ^= x >> 16;
  x *= 0x7feb352du;
  x ^= x >> 15;
  x *= 0x846ca68bu;
  return x ^ (x >> 16);
}
// A point's own number, from where it is: the sampler numbers points in whatever order its threads
// run, so anything drawn from a point (a stroke's turn and colour, the order of points equally
// near) comes from its position, and a frame draws the same every time.
uint splatSeed(vec3 centre) {
  return splatHash(floatBitsToUint(centre.x) ^ splatHash(floatBitsToUint(centre.y) ^ splatHash(floatBitsToUint(centre.z))));
}

// The view depth at which a pixel's ray (unit forward part: its t is the view depth) meets a point's
// tangent plane (centre q relative to the camera, normal n, disc radius r): the surface's depth in
// the pixel the point falls in (the SDF pass's, for the pixel's own point). A nearly edge-on point,
// or one whose plane the ray meets farther from it than four radii or eight pixels' footprints at
// its depth (a silhouette's), at its centre's depth z. (That reach grows as the plane turns from
// the ray, up to 4 times: a pixel's ray meets a floor seen at a grazing angle far from any point in
// the pixel, and the centre's depth there was metres nearer than the floor's, outside the shadows
// on it. Measured when the splat took this depth for its key: the default scene's mean depth error
// against march 0.30 -> 0.26 mm, 33.2 -> 34.1 dB; the reach grown up to 16 times drew the other
// scenes' curved silhouettes worse.)
float splatPixelDepth(vec3 q, vec3 n, float r, vec3 ray, float z) {
  float rn = dot(ray, n), t = dot(q, n) / rn;
  vec3 off = ray * t - q;
  float reach = max(4.0 * r, 8.0 * frame.march.w * z) / max(abs(rn) / length(ray), 0.25);
  return abs(rn) > 1e-4 * length(ray) && t > 0.0 && dot(off, off) <= reach * reach ? t : z;
}

// splat.style brush (after Dreams' painterly strokes): each point a stroke in its tangent plane,
// an ellipse 2.5 radii long (0.8 to 1.2 of that by the point's hash) and one radius wide, turned
// about the normal by the hash; its edge dithered per pixel and stroke (soft where frames
// accumulate), its colour varied a little. Returns how far off the stroke the ray passes (<= 1:
// on it), as a disc's (off / radius)^2.
float splatUnit(uint x) { return float(splatHash(x) >> 8) / 16777216.0; }
float splatStroke(vec3 off, vec3 n, float r, uint point, uvec2 pixel) {  // (point: its splatSeed)
  vec3 t0 = normalize(cross(n, abs(n.y) < 0.9 ? vec3(0.0, 1.0, 0.0) : vec3(1.0, 0.0, 0.0)));
  float a = 6.2831853 * splatUnit(point);
  vec3 u = cos(a) * t0 + sin(a) * cross(n, t0), v = cross(n, u);
  float length = 2.5 * r * (0.8 + 0.4 * splatUnit(point ^ 0x9e3779b9u));
  vec2 e = vec2(dot(off, u) / length, dot(off, v) / r);
  float edge = 1.0 - 0.4 * splatUnit(point * 747796405u + pixel.x * 2891336453u + pixel.y * 277803737u);
  return dot(e, e) / edge;
}
vec3 splatStrokeTint(uint point) { return vec3(0.85 + 0.3 * splatUnit(point ^ 0x85ebca6bu)); }
#endif

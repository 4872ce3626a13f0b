// Splat mode's points as the splat and its resolve see them (shaders/splat.comp.glsl, sdf.frag.glsl).
#ifndef HYBRID_SPLAT_GLSL
#define HYBRID_SPLAT_GLSL

// The view depth at which a pixel's ray (unit forward part: its t is the view depth) meets a point's
// tangent plane (centre q relative to the camera, normal n, disc radius r): the surface's depth in
// the pixel the point falls in. A nearly edge-on point, or one whose plane the ray meets farther
// from it than four radii or eight pixels' footprints at its depth (a silhouette's), at its
// centre's depth z.
float splatPixelDepth(vec3 q, vec3 n, float r, vec3 ray, float z) {
  float rn = dot(ray, n), t = dot(q, n) / rn;
  vec3 off = ray * t - q;
  float reach = max(4.0 * r, 8.0 * frame.march.w * z);
  return abs(rn) > 1e-4 * length(ray) && t > 0.0 && dot(off, off) <= reach * reach ? t : z;
}
#endif

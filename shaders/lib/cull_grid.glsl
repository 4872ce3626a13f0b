// The culling grid's buffers (compile/sdf_cull.h) and the cell a point falls in. Included before
// the generated map when the scene has culled roots. Texel buffers, not storage buffers: llvmpipe
// gathers texels, but reads a storage buffer at per-pixel offsets lane by lane, in a loop that
// also makes pipelines take minutes to compile.

// The grid's header (two texels), then every scene parameter: the culled roots' structure
// functions read theirs from here.
layout(set = 0, binding = BINDING_CULL_PARAMS) uniform samplerBuffer cullParams;
// Per cell the candidate offsets by structure and the cell's margin, then the candidates' parameter
// bases.
layout(set = 0, binding = BINDING_CULL_LISTS) uniform usamplerBuffer cullLists;

#define CP(i) texelFetch(cullParams, (i) + 2)
#define CL(i) int(texelFetch(cullLists, (i)).x)
#define CL_FLOAT(i) uintBitsToFloat(texelFetch(cullLists, (i)).x)
#define XFC(o, p) vec3(dot(CP(o), vec4(p, 1.0)), dot(CP((o) + 1), vec4(p, 1.0)), dot(CP((o) + 2), vec4(p, 1.0)))

struct CullCell {
  int offsets;  // CL index of the cell's first structure offset
  float bound;  // no root outside the cell's lists is nearer than this
};

// A point outside the grid takes the nearest cell: q, its projection onto the grid's box, is no
// farther from any root than p (the roots lie inside), and p - q is orthogonal to the way in, so
// |p - x|^2 >= |p - q|^2 + |q - x|^2. From q, an unlisted root lies beyond one of the cell's inner
// faces (outer faces have nothing behind them) and then more than the margin away.
CullCell cullCell(vec3 p, int stride) {
  vec4 gridMin = texelFetch(cullParams, 0), gridDims = texelFetch(cullParams, 1);  // (dims.w: 0)
  float size = gridMin.w;
  vec3 dims = gridDims.xyz;
  vec3 q = clamp(p, gridMin.xyz, gridMin.xyz + dims * size);
  vec3 c = clamp(floor((q - gridMin.xyz) / size), vec3(0.0), dims - 1.0);
  vec3 lo = gridMin.xyz + c * size;
  vec3 toLo = mix(vec3(1e18), q - lo, greaterThan(c, vec3(0.5)));
  vec3 toHi = mix(vec3(1e18), lo + size - q, lessThan(c, dims - 1.5));
  vec3 near = min(toLo, toHi);
  int cell = int(c.x + dims.x * (c.y + dims.y * c.z));
  float inside = CL_FLOAT(cell * stride + stride - 1) + min(near.x, min(near.y, near.z));
  vec3 outside = p - q;
  return CullCell(cell * stride, sqrt(dot(outside, outside) + inside * inside));
}

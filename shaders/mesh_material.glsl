// A glTF material as the mesh passes read it: bindings, UV sets and transforms, and the surface
// it describes at this fragment (shared by the G-buffer and the forward blend pass).
layout(set = 0, binding = MESH_BINDING_MATERIAL, std140) uniform MaterialBlock { GpuMaterial material; };
layout(set = 0, binding = MESH_BINDING_BASE_COLOR) uniform sampler2D baseColorTex;
layout(set = 0, binding = MESH_BINDING_METAL_ROUGH) uniform sampler2D metalRoughTex;
layout(set = 0, binding = MESH_BINDING_NORMAL) uniform sampler2D normalTex;
layout(set = 0, binding = MESH_BINDING_OCCLUSION) uniform sampler2D occlusionTex;
layout(set = 0, binding = MESH_BINDING_EMISSIVE) uniform sampler2D emissiveTex;
layout(location = 0) in vec3 inNormal;
layout(location = 1) in vec4 inTangent;
layout(location = 2) in vec2 inUV0;
layout(location = 3) in vec2 inUV1;
layout(location = 4) in vec4 inColor;

struct Surface {
  vec4 base;  // colour and alpha
  float metallic, roughness, occlusion;
  vec3 normal;
  vec3 emissive;
};

// Texture k's coordinates: its UV set through its KHR_texture_transform.
vec2 uvFor(int k, float set) {
  vec2 uv = set > 0.5 ? inUV1 : inUV0;
  return vec2(dot(material.uvTransform[2 * k].xyz, vec3(uv, 1.0)), dot(material.uvTransform[2 * k + 1].xyz, vec3(uv, 1.0)));
}

Surface surface() {
  Surface s;
  s.base = texture(baseColorTex, uvFor(0, material.texCoords.x)) * material.baseColor * inColor;
  vec4 mr = texture(metalRoughTex, uvFor(1, material.texCoords.y));
  s.metallic = clamp(material.factors.x * mr.b, 0.0, 1.0);
  s.roughness = clamp(material.factors.y * mr.g, 0.0, 1.0);
  // (Points and lines without normals have zero ones: unlit, s.normal stays 0; see unlit().)
  bool lit = dot(inNormal, inNormal) > 0.0;
  vec3 n = lit ? normalize(inNormal) : vec3(0.0);
  if (!gl_FrontFacing) n = -n;  // double-sided: the back face's own normal
  if (lit && dot(inTangent.xyz, inTangent.xyz) > 1e-12) {
    vec3 t = normalize(inTangent.xyz - n * dot(n, inTangent.xyz));
    vec3 b = cross(n, t) * (inTangent.w < 0.0 ? -1.0 : 1.0);
    vec3 tn = texture(normalTex, uvFor(2, material.texCoords.z)).xyz * 2.0 - 1.0;
    tn.xy *= material.factors.z;
    n = normalize(mat3(t, b, n) * tn);
  }
  s.normal = n;
  s.occlusion = mix(1.0, texture(occlusionTex, uvFor(3, material.texCoords.w)).r, material.factors.w);
  s.emissive = texture(emissiveTex, uvFor(4, material.options.x)).rgb * material.emissive.rgb;
  return s;
}

// glTF's points and lines without normals are drawn without lighting: base colour plus emissive.
bool unlit(Surface s) { return dot(s.normal, s.normal) == 0.0; }

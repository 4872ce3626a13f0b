#pragma once
// The shaders compiled at build time (glslangValidator), as SPIR-V words.
#include <cstddef>
#include <cstdint>

namespace hybrid {
enum class StaticShader {
  fullscreen_vert, resolve_comp, tonemap_comp, temporal_comp, temporal_tiles_comp, lighting_tiles_comp, lighting_tile_vert, resolve_sampled_comp, history_depth_frag, sky_fill_frag, mesh_depth_vert, mesh_depth_frag, mesh_gbuffer_vert, mesh_gbuffer_frag, mesh_forward_frag, clouds_comp, clouds_grid_comp, clouds_composite_comp, cloud_light_map_comp, mesh_light_map_comp, clouds_sky_comp, clouds_fallback_comp,
  splat_comp, splat_args_comp, splat_keep_comp, splat_compact_comp, mesh_points_splat_comp, mesh_points_frag, upscale_vert, upscale_frag,
  clouds_comp_nanovdb, clouds_grid_comp_nanovdb, clouds_composite_comp_nanovdb, clouds_sky_comp_nanovdb, clouds_fallback_comp_nanovdb
};
struct StaticSpirv {
  const uint32_t* code;
  size_t bytes;
};
StaticSpirv staticSpirv(StaticShader shader);
}  // namespace hybrid

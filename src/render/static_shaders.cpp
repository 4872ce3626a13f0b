#include "render/static_shaders.h"

#include "spirv_table.h"

namespace hybrid {
StaticSpirv staticSpirv(StaticShader shader) {
  switch (shader) {
    case StaticShader::fullscreen_vert: return {spirv_fullscreen_vert, sizeof(spirv_fullscreen_vert)};
    case StaticShader::resolve_comp: return {spirv_resolve_comp, sizeof(spirv_resolve_comp)};
    case StaticShader::resolve_sampled_comp: return {spirv_resolve_sampled_comp, sizeof(spirv_resolve_sampled_comp)};
    case StaticShader::history_depth_frag: return {spirv_history_depth_frag, sizeof(spirv_history_depth_frag)};
    case StaticShader::sky_fill_frag: return {spirv_sky_fill_frag, sizeof(spirv_sky_fill_frag)};
    case StaticShader::temporal_comp: return {spirv_temporal_comp, sizeof(spirv_temporal_comp)};
    case StaticShader::temporal_tiles_comp: return {spirv_temporal_tiles_comp, sizeof(spirv_temporal_tiles_comp)};
    case StaticShader::lighting_tiles_comp: return {spirv_lighting_tiles_comp, sizeof(spirv_lighting_tiles_comp)};
    case StaticShader::lighting_tile_vert: return {spirv_lighting_tile_vert, sizeof(spirv_lighting_tile_vert)};
    case StaticShader::mesh_depth_vert: return {spirv_mesh_depth_vert, sizeof(spirv_mesh_depth_vert)};
    case StaticShader::mesh_depth_frag: return {spirv_mesh_depth_frag, sizeof(spirv_mesh_depth_frag)};
    case StaticShader::mesh_gbuffer_vert: return {spirv_mesh_gbuffer_vert, sizeof(spirv_mesh_gbuffer_vert)};
    case StaticShader::mesh_gbuffer_frag: return {spirv_mesh_gbuffer_frag, sizeof(spirv_mesh_gbuffer_frag)};
    case StaticShader::mesh_forward_frag: return {spirv_mesh_forward_frag, sizeof(spirv_mesh_forward_frag)};
    case StaticShader::clouds_comp: return {spirv_clouds_comp, sizeof(spirv_clouds_comp)};
    case StaticShader::clouds_grid_comp: return {spirv_clouds_grid_comp, sizeof(spirv_clouds_grid_comp)};
    case StaticShader::clouds_composite_comp: return {spirv_clouds_composite_comp, sizeof(spirv_clouds_composite_comp)};
    case StaticShader::cloud_light_map_comp: return {spirv_cloud_light_map_comp, sizeof(spirv_cloud_light_map_comp)};
    case StaticShader::mesh_light_map_comp: return {spirv_mesh_light_map_comp, sizeof(spirv_mesh_light_map_comp)};
    case StaticShader::splat_comp: return {spirv_splat_comp, sizeof(spirv_splat_comp)};
    case StaticShader::splat_args_comp: return {spirv_splat_args_comp, sizeof(spirv_splat_args_comp)};
    case StaticShader::splat_keep_comp: return {spirv_splat_keep_comp, sizeof(spirv_splat_keep_comp)};
    case StaticShader::splat_compact_comp: return {spirv_splat_compact_comp, sizeof(spirv_splat_compact_comp)};
    case StaticShader::mesh_points_splat_comp: return {spirv_mesh_points_splat_comp, sizeof(spirv_mesh_points_splat_comp)};
    case StaticShader::mesh_points_frag: return {spirv_mesh_points_frag, sizeof(spirv_mesh_points_frag)};
    case StaticShader::upscale_vert: return {spirv_upscale_vert, sizeof(spirv_upscale_vert)};
    case StaticShader::upscale_frag: return {spirv_upscale_frag, sizeof(spirv_upscale_frag)};
    case StaticShader::clouds_sky_comp: return {spirv_clouds_sky_comp, sizeof(spirv_clouds_sky_comp)};
    case StaticShader::clouds_fallback_comp: return {spirv_clouds_fallback_comp, sizeof(spirv_clouds_fallback_comp)};
    case StaticShader::clouds_comp_nanovdb: return {spirv_clouds_comp_nanovdb, sizeof(spirv_clouds_comp_nanovdb)};
    case StaticShader::clouds_grid_comp_nanovdb: return {spirv_clouds_grid_comp_nanovdb, sizeof(spirv_clouds_grid_comp_nanovdb)};
    case StaticShader::clouds_composite_comp_nanovdb: return {spirv_clouds_composite_comp_nanovdb, sizeof(spirv_clouds_composite_comp_nanovdb)};
    case StaticShader::clouds_sky_comp_nanovdb: return {spirv_clouds_sky_comp_nanovdb, sizeof(spirv_clouds_sky_comp_nanovdb)};
    case StaticShader::clouds_fallback_comp_nanovdb: return {spirv_clouds_fallback_comp_nanovdb, sizeof(spirv_clouds_fallback_comp_nanovdb)};
    default: return {spirv_tonemap_comp, sizeof(spirv_tonemap_comp)};
  }
}
}  // namespace hybrid

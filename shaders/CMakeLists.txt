# GLSL passes compiled to SPIR-V headers at build time (see cmake/Shaders.cmake).
vkshade_add_shaders(TARGET vkshade_shaders SOURCES
  vertex.comp
  setup.comp
  args.comp
  raster.comp
  raster_fused.comp
  bins.comp
  bins_fused.comp
  shade.comp
  planes.comp
  facets.comp
  fastphong.comp
  tiles.comp
  peelargs.comp
  composite.comp
  draw.vert
  pull.vert
  draw.frag
  peel.frag
)

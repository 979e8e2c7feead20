# lasyn_render: everything visual, built on lasyn_core alone (never on synth). One library per
# part, each depending only on the parts below it:
#   avatar (meshes: the procedural head, imported heads)
#   film (frame buffers, denoising, tone mapping, PNG/EXR)   video (H.264/AAC in MP4)
#   rig (markers -> vertices) <- avatar       raytracer (Embree) <- avatar, film
find_package(assimp REQUIRED)

function(lasyn_render_part name)
  file(GLOB sources CONFIGURE_DEPENDS ${name}/*.cpp)
  add_library(lasyn_${name} STATIC ${sources})
  target_include_directories(lasyn_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(lasyn_${name} PUBLIC lasyn_core ${ARGN})
endfunction()

lasyn_render_part(avatar PRIVATE assimp::assimp)
lasyn_render_part(rig PUBLIC lasyn_avatar)
if(LASYN_FUZZ)
  return()  # the fuzz build needs the mesh importer and the rig alone
endif()

find_package(embree 3 REQUIRED)
find_package(TBB REQUIRED)
# Debian's OpenImageIO and Imath CMake packages name programs and Python modules that their -dev
# packages do not install, so both libraries come through pkg-config.
pkg_check_modules(OPENIMAGEIO REQUIRED IMPORTED_TARGET OpenImageIO)
pkg_check_modules(OPENEXR REQUIRED IMPORTED_TARGET OpenEXR>=3)
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET
  libavcodec libavformat libavutil libswscale libswresample)
lasyn_render_part(film PRIVATE PkgConfig::OPENIMAGEIO PkgConfig::OPENEXR)
lasyn_render_part(video PRIVATE PkgConfig::LIBAV)
lasyn_render_part(raytracer PUBLIC lasyn_avatar lasyn_film PRIVATE embree TBB::tbb)

add_library(lasyn_render INTERFACE)
target_link_libraries(lasyn_render INTERFACE
  lasyn_avatar lasyn_film lasyn_video lasyn_rig lasyn_raytracer)

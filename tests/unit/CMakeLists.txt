# Unit tests mirror the libraries' folders: tests/unit/FOLDER/NAME_test.cpp tests the library
# built from FOLDER (src/FOLDER, or FOLDER itself for synth and render/*) and links that
# library, the test support and GoogleTest alone, so that a change in one library relinks its
# own tests and those of the libraries above it, and no others. One executable per test file,
# named after its path: formats/bvh_test.cpp -> unit_formats_bvh_test,
# render/rig/face_rig_test.cpp -> unit_render_rig_face_rig_test.
file(GLOB_RECURSE sources CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} *_test.cpp)
foreach(source ${sources})
  get_filename_component(folder ${source} DIRECTORY)
  get_filename_component(name ${source} NAME_WE)
  get_property(library GLOBAL PROPERTY lasyn_library_in_${folder})
  if(NOT library)
    message(FATAL_ERROR "tests/unit/${source}: no lasyn_library() is built from ${folder}")
  endif()
  string(REPLACE "/" "_" prefix ${folder})
  set(target unit_${prefix}_${name})
  add_executable(${target} ${source})
  target_link_libraries(${target} PRIVATE ${library} lasyn_test_support GTest::gtest_main)
  lasyn_gtest(${target} unit)
endforeach()

# What some tests use besides their library, each for a reason of its own: an oracle that is a
# library, a library its library keeps private, or another library's output as a test signal.
pkg_check_modules(TEST_OPENIMAGEIO REQUIRED IMPORTED_TARGET OpenImageIO)
find_package(assimp REQUIRED)
# libsndfile writes the files that audio_file reads, independently of write_wav16.
target_link_libraries(unit_formats_audio_file_test PRIVATE PkgConfig::SNDFILE)
# OpenImageIO reads the EXR channels back.
target_link_libraries(unit_render_film_exr_file_test PRIVATE PkgConfig::TEST_OPENIMAGEIO)
# assimp's own exporters write the glTF, GLB and FBX files the importer is checked against.
target_link_libraries(unit_render_avatar_mesh_import_test PRIVATE assimp::assimp)
# The demo corpus's glottal source and resonators make the voice the features are measured on.
target_link_libraries(unit_synth_audio_features_test PRIVATE lasyn_demo_corpus)
# The demo corpus's laughing face is the motion the world markers are fitted to.
target_link_libraries(unit_face_world_markers_test PRIVATE lasyn_demo_corpus)
# assimp reads the animated glTF back: its targets, names and keys.
target_link_libraries(unit_formats_gltf_animation_test PRIVATE assimp::assimp)

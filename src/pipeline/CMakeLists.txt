# lasyn_pipeline: the stages that chain the libraries below it.
file(GLOB LASYN_PIPELINE_SOURCES CONFIGURE_DEPENDS *.cpp)
add_library(lasyn_pipeline STATIC ${LASYN_PIPELINE_SOURCES})
target_link_libraries(lasyn_pipeline PUBLIC lasyn_core lasyn_corpus lasyn_synth lasyn_render)

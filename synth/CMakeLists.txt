# lasyn_synth: statistical modelling and signal processing; depends on lasyn_core only.
file(GLOB LASYN_SYNTH_SOURCES CONFIGURE_DEPENDS *.cpp)
add_library(lasyn_synth STATIC ${LASYN_SYNTH_SOURCES})
target_link_libraries(lasyn_synth PUBLIC lasyn_core)

# lasyn_core: data types, file formats and the marker set. Everything else builds on it.
file(GLOB LASYN_CORE_SOURCES CONFIGURE_DEPENDS core/*.cpp formats/*.cpp face/*.cpp)
add_library(lasyn_core STATIC ${LASYN_CORE_SOURCES})
target_include_directories(lasyn_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR})
target_link_libraries(lasyn_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json fmt::fmt Threads::Threads
  PRIVATE PkgConfig::SNDFILE)

# lasyn_corpus: the generator of the embedded demo laughter corpus.
file(GLOB LASYN_CORPUS_SOURCES CONFIGURE_DEPENDS corpus/*.cpp)
add_library(lasyn_corpus STATIC ${LASYN_CORPUS_SOURCES})
target_link_libraries(lasyn_corpus PUBLIC lasyn_core)

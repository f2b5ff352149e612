find_package(TinyGLTF CONFIG REQUIRED)
find_package(nlohmann_json 3 CONFIG REQUIRED)
add_library(live_io_gltf_import STATIC gltf_reader.cpp)
target_include_directories(live_io_gltf_import PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../include)
# nlohmann_json reads the JSON once before tinygltf, for places and references tinygltf does not
# report; it is the same JSON library tinygltf was built with.
target_link_libraries(live_io_gltf_import PUBLIC live_host PRIVATE TinyGLTF::TinyGLTF
                      nlohmann_json::nlohmann_json)
set_target_properties(live_io_gltf_import PROPERTIES POSITION_INDEPENDENT_CODE ON)

# server/: everything that talks to the outside world. JSON lives only in
# floatarm_codec, which the CLI (and later the HTTP API) share.

# floatarm_codec: JSON and CSV <-> core specs, states and results (nlohmann-json).
file(GLOB FLOATARM_CODEC_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/codec/src/*.cpp)
add_library(floatarm_codec STATIC ${FLOATARM_CODEC_SOURCES})
target_include_directories(floatarm_codec PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/codec/include)
target_link_libraries(floatarm_codec PUBLIC floatarm_core floatarm_study nlohmann_json::nlohmann_json)

# floatarm: the command-line tool, one file per subcommand behind a dispatcher.
file(GLOB FLOATARM_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(floatarm ${FLOATARM_CLI_SOURCES})
target_link_libraries(floatarm PRIVATE floatarm_codec floatarm_study)
target_compile_definitions(floatarm PRIVATE FLOATARM_VERSION="${PROJECT_VERSION}")
set_target_properties(floatarm PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# server/: everything that talks to the outside world. JSON lives only in
# floatarm_codec, which the CLI (and later the HTTP API) share.

# floatarm_codec: JSON and CSV <-> core specs, states and results (nlohmann-json).
file(GLOB FLOATARM_CODEC_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/codec/src/*.cpp)
add_library(floatarm_codec STATIC ${FLOATARM_CODEC_SOURCES})
target_include_directories(floatarm_codec PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/codec/include)
target_link_libraries(floatarm_codec PUBLIC floatarm_core floatarm_study nlohmann_json::nlohmann_json)

# floatarm_store: the store of `floatarm serve`, one interface (store.hpp) and
# its backends (src/sqlite/: SQLite); every SQL statement lives here.
find_package(SQLite3 REQUIRED)
file(GLOB FLOATARM_STORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/store/src/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/store/src/sqlite/*.cpp)
add_library(floatarm_store STATIC ${FLOATARM_STORE_SOURCES})
target_include_directories(floatarm_store PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/store/include)
target_link_libraries(floatarm_store PUBLIC SQLite::SQLite3 Threads::Threads)

# floatarm_service: jobs, sweeps and studies over the store, the worker pool.
file(GLOB FLOATARM_SERVICE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/service/src/*.cpp)
add_library(floatarm_service STATIC ${FLOATARM_SERVICE_SOURCES})
target_include_directories(floatarm_service PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/service/include)
target_link_libraries(floatarm_service PUBLIC floatarm_store floatarm_codec floatarm_study)
target_compile_definitions(floatarm_service PRIVATE FLOATARM_VERSION="${PROJECT_VERSION}")

# floatarm_http: the REST API (cpp-httplib) over the services, and the static dashboard.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)  # GLOBAL: tests/ links it too
file(GLOB FLOATARM_HTTP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/http/src/*.cpp)
add_library(floatarm_http STATIC ${FLOATARM_HTTP_SOURCES})
target_include_directories(floatarm_http PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/http/include)
target_link_libraries(floatarm_http PUBLIC floatarm_service PkgConfig::HTTPLIB)
# The OpenAPI document is a file of its own, compiled in as a string.
set(FLOATARM_OPENAPI ${CMAKE_CURRENT_SOURCE_DIR}/http/openapi.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${FLOATARM_OPENAPI})
file(READ ${FLOATARM_OPENAPI} FLOATARM_OPENAPI_TEXT)
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/openapi_text.hpp
  CONTENT "#pragma once\n// Generated from server/http/openapi.json.\ninline constexpr const char* kOpenApiText = R\"floatarm_openapi(@FLOATARM_OPENAPI_TEXT@)floatarm_openapi\";\n"
  @ONLY)
target_include_directories(floatarm_http PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)


# floatarm: the command-line tool, one file per subcommand behind a dispatcher.
file(GLOB FLOATARM_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(floatarm ${FLOATARM_CLI_SOURCES})
target_link_libraries(floatarm PRIVATE floatarm_http floatarm_codec floatarm_study)
target_compile_definitions(floatarm PRIVATE FLOATARM_VERSION="${PROJECT_VERSION}"
  FLOATARM_DEFAULT_WEB_ROOT="${PROJECT_SOURCE_DIR}/web/dist")
set_target_properties(floatarm PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

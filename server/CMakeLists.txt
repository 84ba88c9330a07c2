# server/: everything that talks to the outside world. JSON and CSV live only
# in the codec, which the CLI and the HTTP API share; the service and HTTP
# targets do not see nlohmann-json (below), so the rule is a build fact.

# floatarm_codec: JSON and CSV <-> core and study specs, results, the store's
# rows and the API's documents. Its public headers (codec/include) speak text
# and structs only; the JSON-level ones (codec/json/include, nlohmann-json)
# come with floatarm_codec_json, for the CLI and the codec's tests.
file(GLOB FLOATARM_CODEC_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/codec/src/*.cpp)
add_library(floatarm_codec STATIC ${FLOATARM_CODEC_SOURCES})
target_include_directories(floatarm_codec PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/codec/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/codec/json/include)
target_link_libraries(floatarm_codec PUBLIC floatarm_core floatarm_study floatarm_store
  PRIVATE nlohmann_json::nlohmann_json)
add_library(floatarm_codec_json INTERFACE)
target_include_directories(floatarm_codec_json INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/codec/json/include)
target_link_libraries(floatarm_codec_json INTERFACE floatarm_codec nlohmann_json::nlohmann_json)

# A target that must not see nlohmann-json: its header's include guards are
# defined, so `#include <nlohmann/json.hpp>` (a system header) brings nothing
# and any use of nlohmann fails to compile.
function(floatarm_without_json target)
  target_compile_definitions(${target} PRIVATE INCLUDE_NLOHMANN_JSON_HPP_ INCLUDE_NLOHMANN_JSON_FWD_HPP_)
endfunction()

# floatarm_store: the store of `floatarm serve` and `floatarm worker`, one
# interface (store.hpp) and its backends (src/sqlite/: SQLite, the embedded
# default; src/postgresql/: PostgreSQL over libpq, for many machines); every
# SQL statement lives here.
find_package(SQLite3 REQUIRED)
file(GLOB FLOATARM_STORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/store/src/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/store/src/sqlite/*.cpp)
if(FLOATARM_WITH_POSTGRESQL)
  find_package(PostgreSQL REQUIRED)
  file(GLOB FLOATARM_POSTGRESQL_SOURCES CONFIGURE_DEPENDS
    ${CMAKE_CURRENT_SOURCE_DIR}/store/src/postgresql/*.cpp)
  list(APPEND FLOATARM_STORE_SOURCES ${FLOATARM_POSTGRESQL_SOURCES})
endif()
add_library(floatarm_store STATIC ${FLOATARM_STORE_SOURCES})
target_include_directories(floatarm_store PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/store/include)
target_link_libraries(floatarm_store PUBLIC SQLite::SQLite3 Threads::Threads)
if(FLOATARM_WITH_POSTGRESQL)
  target_link_libraries(floatarm_store PRIVATE PostgreSQL::PostgreSQL)
  target_compile_definitions(floatarm_store PUBLIC FLOATARM_WITH_POSTGRESQL)
endif()

# floatarm_service: jobs, sweeps and studies over the store, the worker pool.
file(GLOB FLOATARM_SERVICE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/service/src/*.cpp)
add_library(floatarm_service STATIC ${FLOATARM_SERVICE_SOURCES})
target_include_directories(floatarm_service PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/service/include)
target_link_libraries(floatarm_service PUBLIC floatarm_store floatarm_codec floatarm_study)
target_compile_definitions(floatarm_service PRIVATE FLOATARM_VERSION="${PROJECT_VERSION}")
floatarm_without_json(floatarm_service)

# floatarm_http: the REST API (cpp-httplib) over the services, and the static dashboard.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)  # GLOBAL: tests/ links it too
file(GLOB FLOATARM_HTTP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/http/src/*.cpp)
add_library(floatarm_http STATIC ${FLOATARM_HTTP_SOURCES})
target_include_directories(floatarm_http PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/http/include)
target_link_libraries(floatarm_http PUBLIC floatarm_service floatarm_codec PkgConfig::HTTPLIB)
floatarm_without_json(floatarm_http)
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
target_link_libraries(floatarm PRIVATE floatarm_http floatarm_codec_json floatarm_study)
target_compile_definitions(floatarm PRIVATE FLOATARM_VERSION="${PROJECT_VERSION}"
  FLOATARM_DEFAULT_WEB_ROOT="${PROJECT_SOURCE_DIR}/web/dist")
set_target_properties(floatarm PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

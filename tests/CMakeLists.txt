# One test program per layer; every *_test.cpp under the layer's folder joins it.
file(GLOB FLOATARM_CORE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*_test.cpp)
add_executable(floatarm_core_tests ${FLOATARM_CORE_TESTS})
target_link_libraries(floatarm_core_tests PRIVATE floatarm_core GTest::gtest_main)
target_include_directories(floatarm_core_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
gtest_discover_tests(floatarm_core_tests DISCOVERY_TIMEOUT 60)

# Sweeps, caches, aggregates and NLopt studies (tiny grids: this also runs under ASan/UBSan).
file(GLOB FLOATARM_STUDY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/study/*_test.cpp)
add_executable(floatarm_study_tests ${FLOATARM_STUDY_TESTS})
target_link_libraries(floatarm_study_tests PRIVATE floatarm_study GTest::gtest_main)
target_include_directories(floatarm_study_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_definitions(floatarm_study_tests PRIVATE FLOATARM_DOCS_DIR="${PROJECT_SOURCE_DIR}/docs")
gtest_discover_tests(floatarm_study_tests DISCOVERY_TIMEOUT 60)

# The codec and the CLI; the CLI tests run the built `floatarm` as a subprocess.
file(GLOB FLOATARM_SERVER_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/server/*_test.cpp)
add_executable(floatarm_server_tests ${FLOATARM_SERVER_TESTS})
target_link_libraries(floatarm_server_tests PRIVATE floatarm_codec_json GTest::gtest_main)
target_include_directories(floatarm_server_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_definitions(floatarm_server_tests PRIVATE
  FLOATARM_CLI_PATH="$<TARGET_FILE:floatarm>"
  FLOATARM_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples"
  FLOATARM_OPENAPI_PATH="${PROJECT_SOURCE_DIR}/server/http/openapi.json")
add_dependencies(floatarm_server_tests floatarm)
gtest_discover_tests(floatarm_server_tests DISCOVERY_TIMEOUT 60)

# A throwaway PostgreSQL server for tests (tests/support/postgres_server.hpp),
# with a database per test; libpq also reads the rows back independently.
if(FLOATARM_WITH_POSTGRESQL)
  find_package(PostgreSQL REQUIRED)
  add_library(floatarm_test_postgres STATIC ${CMAKE_CURRENT_SOURCE_DIR}/support/postgres_server.cpp)
  target_include_directories(floatarm_test_postgres PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_link_libraries(floatarm_test_postgres PUBLIC PostgreSQL::PostgreSQL GTest::gtest)
endif()

# The store on temporary SQLite files and, with FLOATARM_WITH_POSTGRESQL, on
# PostgreSQL databases of a throwaway server (postgres_*_test.cpp need it).
file(GLOB FLOATARM_STORE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/store/*_test.cpp)
if(NOT FLOATARM_WITH_POSTGRESQL)
  list(FILTER FLOATARM_STORE_TESTS EXCLUDE REGEX "/postgres_[^/]*_test\\.cpp$")
endif()
if(FLOATARM_STORE_TESTS)
  add_executable(floatarm_store_tests ${FLOATARM_STORE_TESTS})
  target_link_libraries(floatarm_store_tests PRIVATE floatarm_store GTest::gmock GTest::gtest_main)
  if(FLOATARM_WITH_POSTGRESQL)
    target_link_libraries(floatarm_store_tests PRIVATE floatarm_test_postgres)
  endif()
  # The SQLite backend's internals (group_commit.hpp, the connection pool) are tested directly too.
  target_include_directories(floatarm_store_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support
                                                          ${PROJECT_SOURCE_DIR}/server/store/src/sqlite)
  gtest_discover_tests(floatarm_store_tests DISCOVERY_TIMEOUT 60)
endif()

# The services (worker pool, submissions, stored results) on temporary SQLite files.
file(GLOB FLOATARM_SERVICE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/service/*_test.cpp)
add_executable(floatarm_service_tests ${FLOATARM_SERVICE_TESTS})
target_link_libraries(floatarm_service_tests PRIVATE floatarm_service floatarm_codec_json GTest::gtest_main)
target_include_directories(floatarm_service_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
gtest_discover_tests(floatarm_service_tests DISCOVERY_TIMEOUT 60)

# The HTTP front's pure parts: request framing and query parsing.
file(GLOB FLOATARM_HTTP_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/http/*_test.cpp)
add_executable(floatarm_http_tests ${FLOATARM_HTTP_TESTS})
target_link_libraries(floatarm_http_tests PRIVATE floatarm_http GTest::gtest_main)
gtest_discover_tests(floatarm_http_tests DISCOVERY_TIMEOUT 60)

# The HTTP API against a real `floatarm serve` process on an ephemeral port.
# The slow-client tests (hundreds of connections held while latencies are
# bounded) are a program of their own whose tests run alone: under `ctest -j`
# another test's server on the same cores would be measured with them.
file(GLOB FLOATARM_API_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/api/*_test.cpp)
set(FLOATARM_API_LOAD_TESTS ${CMAKE_CURRENT_SOURCE_DIR}/api/slow_clients_test.cpp)
list(REMOVE_ITEM FLOATARM_API_TESTS ${FLOATARM_API_LOAD_TESTS} ${CMAKE_CURRENT_SOURCE_DIR}/api/memory_bound_test.cpp)
# The memory bounds hold for glibc's allocator; a sanitizer's keeps freed
# memory in quarantine by design, so they are built without sanitizers only.
if(NOT FLOATARM_SANITIZE)
  list(APPEND FLOATARM_API_LOAD_TESTS ${CMAKE_CURRENT_SOURCE_DIR}/api/memory_bound_test.cpp)
endif()
if(FLOATARM_API_TESTS)
  # SQLite: the durability tests read which points a stopped server holds from its file.
  find_package(SQLite3 REQUIRED)
  foreach(program floatarm_api_tests floatarm_api_load_tests)
    if(program STREQUAL "floatarm_api_tests")
      add_executable(${program} ${FLOATARM_API_TESTS})
    else()
      add_executable(${program} ${FLOATARM_API_LOAD_TESTS})
    endif()
    target_link_libraries(${program} PRIVATE PkgConfig::HTTPLIB nlohmann_json::nlohmann_json
      SQLite::SQLite3 Threads::Threads GTest::gtest_main)
    target_include_directories(${program} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
    target_compile_definitions(${program} PRIVATE
      FLOATARM_CLI_PATH="$<TARGET_FILE:floatarm>"
      FLOATARM_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
    add_dependencies(${program} floatarm)
  endforeach()
  gtest_discover_tests(floatarm_api_tests DISCOVERY_TIMEOUT 60)
  gtest_discover_tests(floatarm_api_load_tests DISCOVERY_TIMEOUT 60 PROPERTIES RUN_SERIAL TRUE)
endif()

# Several `floatarm worker` processes and a `floatarm serve --workers 0` front
# end on one store (a database of the shared throwaway PostgreSQL server, or
# one SQLite file): kill -9, SIGSTOP past a lease, the front end killed, the
# database crashed. Slow (about 2 minutes in all) and timing-bound, so each
# test runs alone (RUN_SERIAL), in the release build only (not built with the
# sanitizers), with the label `scale` (ctest -L scale, or -LE scale to leave
# them out).
file(GLOB FLOATARM_SCALE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scale/*_test.cpp)
if(FLOATARM_WITH_POSTGRESQL AND NOT FLOATARM_SANITIZE AND FLOATARM_SCALE_TESTS)
  add_executable(floatarm_scale_tests ${FLOATARM_SCALE_TESTS})
  target_link_libraries(floatarm_scale_tests PRIVATE floatarm_test_postgres PkgConfig::HTTPLIB
    nlohmann_json::nlohmann_json Threads::Threads GTest::gtest_main)
  target_include_directories(floatarm_scale_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/api
                                                          ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_definitions(floatarm_scale_tests PRIVATE
    FLOATARM_CLI_PATH="$<TARGET_FILE:floatarm>"
    FLOATARM_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
  add_dependencies(floatarm_scale_tests floatarm)
  gtest_discover_tests(floatarm_scale_tests DISCOVERY_TIMEOUT 60
    PROPERTIES RUN_SERIAL TRUE LABELS scale TIMEOUT 150)
endif()

if(FLOATARM_WITH_MUJOCO)
  find_package(mujoco REQUIRED)
  file(GLOB FLOATARM_MUJOCO_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mujoco/*_test.cpp)
  if(FLOATARM_MUJOCO_TESTS)
    add_executable(floatarm_mujoco_tests ${FLOATARM_MUJOCO_TESTS})
    target_link_libraries(floatarm_mujoco_tests PRIVATE floatarm_core mujoco::mujoco GTest::gtest_main)
    target_include_directories(floatarm_mujoco_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
    gtest_discover_tests(floatarm_mujoco_tests DISCOVERY_TIMEOUT 60)
  endif()
endif()

# The dashboard in headless Chromium (playwright-core from web/node_modules)
# against a real `floatarm serve`; scripts/build-web.sh builds web/dist first.
# Screenshots are kept in web-test-artifacts/ of the build folder.
if(FLOATARM_BROWSER_TESTS)
  find_program(FLOATARM_NODE node REQUIRED)
  add_test(NAME web_dashboard
    COMMAND ${FLOATARM_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/web/dashboard_test.mjs
      --floatarm $<TARGET_FILE:floatarm>
      --web-root ${PROJECT_SOURCE_DIR}/web/dist
      --artifacts ${CMAKE_BINARY_DIR}/web-test-artifacts)
  set_tests_properties(web_dashboard PROPERTIES TIMEOUT 240 RUN_SERIAL TRUE)
endif()

# Build facts: with the service's settings, neither nlohmann-json nor the
# codec's JSON-level headers can be used (server/CMakeLists.txt). Each probe is
# built by its test, which passes only when the compiler refuses it for that reason.
foreach(probe service_uses_nlohmann service_uses_codec_json)
  add_executable(floatarm_probe_${probe} EXCLUDE_FROM_ALL ${CMAKE_CURRENT_SOURCE_DIR}/build/${probe}.cpp)
  target_link_libraries(floatarm_probe_${probe} PRIVATE floatarm_service)
  floatarm_without_json(floatarm_probe_${probe})
  add_test(NAME build_${probe}_is_refused
    COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target floatarm_probe_${probe})
endforeach()
set_tests_properties(build_service_uses_nlohmann_is_refused PROPERTIES
  PASS_REGULAR_EXPRESSION "nlohmann[^ ]* has not been declared")
set_tests_properties(build_service_uses_codec_json_is_refused PROPERTIES
  PASS_REGULAR_EXPRESSION "json_scenario.hpp: No such file or directory")

# The libFuzzer targets (docs/fuzzing.md), built when FLOATARM_FUZZ is on, in a
# build folder of their own: `cmake --build build-fuzz --target floatarm_fuzz`
# builds every target into build-fuzz/fuzz/ and only the libraries they link.
# Each target's seed corpus is corpus/<name>/, its dictionary dict/<name>.dict.

# What the targets share: the allowed refusals and the round-trip comparison.
add_library(floatarm_fuzz_support STATIC support/fuzz_support.cpp)
target_include_directories(floatarm_fuzz_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(floatarm_fuzz_support PUBLIC floatarm_codec_json)

add_custom_target(floatarm_fuzz)

# floatarm_fuzz_target(<name> <source> [LINK <library>...]): the executable
# fuzz/fuzz_<name>, linked with libFuzzer's main, the support library (and so
# the codec) and the LINK libraries (e.g. floatarm_http for a handler target).
function(floatarm_fuzz_target name source)
  cmake_parse_arguments(PARSE_ARGV 2 FUZZ "" "" "LINK")
  add_executable(fuzz_${name} ${source})
  target_link_libraries(fuzz_${name} PRIVATE floatarm_fuzz_support ${FUZZ_LINK})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  add_dependencies(floatarm_fuzz fuzz_${name})
endfunction()

floatarm_fuzz_target(json_text targets/json_text_fuzz.cpp)
floatarm_fuzz_target(model targets/model_fuzz.cpp)
floatarm_fuzz_target(scenario targets/scenario_fuzz.cpp)
floatarm_fuzz_target(sweep targets/sweep_fuzz.cpp)
floatarm_fuzz_target(study targets/study_fuzz.cpp)
floatarm_fuzz_target(schedule_bound targets/schedule_bound_fuzz.cpp)
floatarm_fuzz_target(heuristics targets/heuristics_fuzz.cpp)
floatarm_fuzz_target(dynamics_input targets/dynamics_input_fuzz.cpp)
floatarm_fuzz_target(open_loop_input targets/open_loop_input_fuzz.cpp)

# The HTTP front's own parsing (server/http): the query string, and bytes as a
# connection sends them through the framing, httplib's parser and router and
# the request guards (their headers are the front's private ones).
floatarm_fuzz_target(query targets/query_fuzz.cpp LINK floatarm_http)
floatarm_fuzz_target(http_request targets/http_request_fuzz.cpp LINK floatarm_http)
target_include_directories(fuzz_http_request PRIVATE ${PROJECT_SOURCE_DIR}/server/http/src)

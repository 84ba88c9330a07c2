# floatarm_study: sweeps over parameter grids, objectives and NLopt refits of the
# §9.1 heuristics, on top of floatarm_core. No HTTP, JSON or SQL here: storage,
# progress and caching are interfaces the server and the CLI implement.
find_package(NLopt REQUIRED)

file(GLOB FLOATARM_STUDY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(floatarm_study STATIC ${FLOATARM_STUDY_SOURCES})
target_include_directories(floatarm_study PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(floatarm_study PUBLIC floatarm_core NLopt::nlopt Threads::Threads)

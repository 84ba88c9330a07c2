# floatarm_core: physics and control. Links Eigen and Boost (Odeint) only.
file(GLOB FLOATARM_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(floatarm_core STATIC ${FLOATARM_CORE_SOURCES})
target_include_directories(floatarm_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(floatarm_core PUBLIC Eigen3::Eigen Boost::headers)

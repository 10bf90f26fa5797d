# Particle-size and parameter distributions. Depends on Boost only.
file(GLOB SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(servolife_distributions STATIC ${SOURCES})
target_include_directories(servolife_distributions PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(servolife_distributions PUBLIC Boost::headers PRIVATE servolife_warnings)

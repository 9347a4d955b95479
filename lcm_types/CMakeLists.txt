# LCM message types: lcm-gen for C++ (header-only target) and Java (a jar for lcm-spy).
find_program(LCM_GEN lcm-gen REQUIRED)
file(GLOB ROPECAGE_LCM_FILES ${CMAKE_CURRENT_SOURCE_DIR}/*.lcm)
set(LCM_CPP_DIR ${CMAKE_CURRENT_BINARY_DIR}/include)
set(LCM_JAVA_DIR ${CMAKE_CURRENT_BINARY_DIR}/java)
set(LCM_CPP_HEADERS)
foreach(f ${ROPECAGE_LCM_FILES})
  get_filename_component(n ${f} NAME_WE)
  list(APPEND LCM_CPP_HEADERS ${LCM_CPP_DIR}/ropecage/${n}.hpp)
endforeach()
add_custom_command(
  OUTPUT ${LCM_CPP_HEADERS}
  COMMAND ${LCM_GEN} --cpp --cpp-hpath ${LCM_CPP_DIR} ${ROPECAGE_LCM_FILES}
  DEPENDS ${ROPECAGE_LCM_FILES}
  COMMENT "lcm-gen --cpp")
add_custom_target(ropecage_lcm_cpp DEPENDS ${LCM_CPP_HEADERS})
add_library(ropecage_lcm_types INTERFACE)
add_dependencies(ropecage_lcm_types ropecage_lcm_cpp)
target_include_directories(ropecage_lcm_types INTERFACE $<BUILD_INTERFACE:${LCM_CPP_DIR}>
                                                     $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(ropecage_lcm_types INTERFACE lcm)
# Installed with the SDK (ropecage::lcm_types: the generated headers, include/ropecage/*_t.hpp).
set_target_properties(ropecage_lcm_types PROPERTIES EXPORT_NAME lcm_types)
install(TARGETS ropecage_lcm_types EXPORT ropecageTargets)
install(DIRECTORY ${LCM_CPP_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

find_package(Java COMPONENTS Development)
set(LCM_JAR /usr/share/java/lcm.jar)
if(Java_JAVAC_EXECUTABLE AND Java_JAR_EXECUTABLE AND EXISTS ${LCM_JAR})
  set(ROPECAGE_TYPES_JAR ${CMAKE_CURRENT_BINARY_DIR}/ropecage_types.jar CACHE INTERNAL "")
  add_custom_command(
    OUTPUT ${ROPECAGE_TYPES_JAR}
    COMMAND ${CMAKE_COMMAND} -E remove_directory ${LCM_JAVA_DIR}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${LCM_JAVA_DIR}/classes
    COMMAND ${LCM_GEN} --java --jpath ${LCM_JAVA_DIR}/src ${ROPECAGE_LCM_FILES}
    COMMAND ${Java_JAVAC_EXECUTABLE} -nowarn -cp ${LCM_JAR} -d ${LCM_JAVA_DIR}/classes ${LCM_JAVA_DIR}/src/ropecage/*.java
    COMMAND ${Java_JAR_EXECUTABLE} cf ${ROPECAGE_TYPES_JAR} -C ${LCM_JAVA_DIR}/classes .
    DEPENDS ${ROPECAGE_LCM_FILES}
    COMMENT "lcm-gen --java and ropecage_types.jar")
  add_custom_target(ropecage_types_jar ALL DEPENDS ${ROPECAGE_TYPES_JAR})
else()
  message(STATUS "javac/jar or ${LCM_JAR} not found: ropecage_types.jar (for lcm-spy) is not built")
endif()

# Offline planner library (configs and result files) and the executables.
add_library(ropecage_planio src/plan_io.cpp)
target_include_directories(ropecage_planio PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ropecage_planio PUBLIC ropecage::rings ropecage::core nlohmann_json::nlohmann_json
                      PRIVATE yaml-cpp)
target_compile_options(ropecage_planio PRIVATE -Wall -Wextra)

add_executable(rc-plan rc_plan.cpp)
target_link_libraries(rc-plan PRIVATE ropecage_planio CLI11::CLI11 spdlog::spdlog)

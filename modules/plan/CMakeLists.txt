# plan: the one orchestration of planning (components -> rings -> grasps),
# its configuration (configs/rings.yaml) and its output (result.json, PLY),
# shared by rc-plan, rc-rings, rc-grasp and rc-collect. Light: it links no
# PCL, Open3D, VTK or OpenCV (views reach rc-plan through the views front
# end, the plugin ropecage_views_frontend.so built from
# pipeline/src/views_frontend.cpp).
ropecage_module(plan
  SOURCES src/config.cpp src/plan.cpp src/result_json.cpp src/ply.cpp src/views.cpp
  DEPS ropecage::grasp ropecage::rings ropecage::topology ropecage::core nlohmann_json::nlohmann_json
  PRIVATE_DEPS yaml-cpp spdlog::spdlog)

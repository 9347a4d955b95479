# Integration tests of the rc-plan command line: each CTest test runs one case
# of rc_plan_cli.sh (bash) with the rc-plan executable, the datasets directory
# and its own work directory under the build tree. Run them with
#   ctest --test-dir build -R rc_plan --output-on-failure
find_program(ROPECAGE_BASH bash)
if(NOT ROPECAGE_BASH)
  message(WARNING "bash not found: the rc-plan integration tests are not registered")
  return()
endif()

set(RC_PLAN_CLI ${CMAKE_CURRENT_SOURCE_DIR}/rc_plan_cli.sh)
set(RC_PLAN_WORK ${CMAKE_CURRENT_BINARY_DIR}/rc_plan)

# rc_plan_test(NAME CASE [extra script arguments...])
function(rc_plan_test name case)
  add_test(NAME rc_plan.${name}
           COMMAND ${ROPECAGE_BASH} ${RC_PLAN_CLI} ${case} $<TARGET_FILE:rc-plan> ${ROPECAGE_DATA_DIR}
                   ${RC_PLAN_WORK}/${name} ${ARGN})
  set_tests_properties(rc_plan.${name} PROPERTIES TIMEOUT 300 LABELS "integration;rc_plan")
endfunction()

rc_plan_test(spool spool)                                   # (a) closed mesh, result.json + rings PLY
rc_plan_test(open_mesh_rejected open_rejected)              # (b) mushroom.off without --repair
rc_plan_test(open_mesh_repaired open_repaired)              # (c) mushroom.off --repair
rc_plan_test(empty_file empty_file)                         # (d)
rc_plan_test(garbage_off garbage)                           # (e)
rc_plan_test(nan_coordinate nan)                            # (f)
rc_plan_test(inf_coordinate inf)                            # (g)
rc_plan_test(index_out_of_range index_out_of_range)         # (h)
rc_plan_test(missing_file missing_file)                     # (i)
rc_plan_test(unknown_extension unknown_extension)           # (j)
rc_plan_test(non_manifold_edge non_manifold_edge)           # (k)
rc_plan_test(soup_stl_welded soup_stl)                      # (l) STL triangle soup
rc_plan_test(soup_obj_welded soup_obj)                      # (l) OBJ triangle soup
rc_plan_test(two_components two_components)                 # (m)
rc_plan_test(bad_up bad_up)                                 # (n)
rc_plan_test(usage_error usage_error)                       # missing/unknown options exit 2
rc_plan_test(config_unknown_key config_unknown_key)         # (o)
rc_plan_test(config_wrong_type config_wrong_type)           # (o)
rc_plan_test(config_unknown_method config_unknown_method)   # (o)
rc_plan_test(config_empty_section config_empty_section)
rc_plan_test(config_defaults config_defaults ${PROJECT_SOURCE_DIR}/configs/rings.yaml)  # configs/rings.yaml
rc_plan_test(rings_cages rings_cages)                       # issue 12: linked / waist / none, ranks, alternates
rc_plan_test(help help)                                     # (p)
rc_plan_test(mesh_out mesh_out)                             # (q)
rc_plan_test(grasps grasps ${PROJECT_SOURCE_DIR}/configs/gripper/rope.yaml)  # caging grasps, hand loops, reasons
rc_plan_test(gripper_errors gripper_errors ${PROJECT_SOURCE_DIR}/configs/gripper/rope.yaml)  # bad gripper files

# The LCM pipeline end to end, in a private network namespace (skipped when
# one cannot be made, e.g. without root).
if(ROPECAGE_BUILD_LCM)
  add_test(NAME pipeline.integration
           COMMAND ${ROPECAGE_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/pipeline_integration.sh
                   $<TARGET_FILE_DIR:rc-launch> ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/pipeline)
  set_tests_properties(pipeline.integration PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77 LABELS "integration;lcm"
                       RUN_SERIAL TRUE)
endif()

if(ROPECAGE_BUILD_LCM)
  # Two network namespaces joined by a veth pair, one stage group per "host"; kill -9 and the journal
  # (that part needs -DROPECAGE_TEST_HOOKS=ON, else the test reports a skip after part 1).
  add_test(NAME pipeline.two_hosts
           COMMAND ${ROPECAGE_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/two_hosts.sh
                   $<TARGET_FILE_DIR:rc-launch> ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/two_hosts
                   $<IF:$<BOOL:${ROPECAGE_TEST_HOOKS}>,hooks,no-hooks>)
  set_tests_properties(pipeline.two_hosts PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77 LABELS "integration;lcm"
                       RUN_SERIAL TRUE)
endif()

# A Java program decodes messages that C++ encoded, with the types jar lcm-spy uses.
if(ROPECAGE_BUILD_LCM AND ROPECAGE_TYPES_JAR)
  add_executable(lcm_encode_samples lcm_encode_samples.cpp)
  target_link_libraries(lcm_encode_samples PRIVATE ropecage::transport)
  find_package(Java COMPONENTS Runtime Development)
  set(JDIR ${CMAKE_CURRENT_BINARY_DIR}/java_decode)
  set(JCP /usr/share/java/lcm.jar:${ROPECAGE_TYPES_JAR})
  add_test(NAME lcm.java_decodes_cpp
           COMMAND ${ROPECAGE_BASH} -c "set -e; mkdir -p ${JDIR}; $<TARGET_FILE:lcm_encode_samples> ${JDIR}; \
${Java_JAVAC_EXECUTABLE} -nowarn -cp ${JCP} -d ${JDIR} ${CMAKE_CURRENT_SOURCE_DIR}/java/DecodeCppMessages.java; \
${Java_JAVA_EXECUTABLE} -cp ${JCP}:${JDIR} DecodeCppMessages ${JDIR}")
  set_tests_properties(lcm.java_decodes_cpp PROPERTIES TIMEOUT 300 LABELS "lcm;java"
                       PASS_REGULAR_EXPRESSION "java decode: 4 C\\+\\+-encoded messages checked, OK")
endif()

# rc-plan on depth-camera views (issue 4): the real Kinect capture gives a closed
# mesh and rings; an empty cloud is rejected with the reconstruction's reason.
add_test(NAME rc_plan.views_kinect_pcd
         COMMAND ${ROPECAGE_BASH} -c "set -e; d=${CMAKE_CURRENT_BINARY_DIR}/rc_plan/views; mkdir -p $d; \
$<TARGET_FILE:rc-plan> ${ROPECAGE_DATA_DIR}/clouds/coffee_mug_1_4_186.pcd --up z --out $d/r.json --mesh-out $d/m.ply \
--log-level warn; grep -q '\"indices\": \"reconstructed\"' $d/r.json; grep -q '\"plane_found\"' $d/r.json; \
$<TARGET_FILE:rc-plan> $d/m.ply --up z --out $d/r2.json --no-grasps --log-level warn; echo views-ok")
set_tests_properties(rc_plan.views_kinect_pcd PROPERTIES TIMEOUT 300 PASS_REGULAR_EXPRESSION "views-ok" LABELS "integration;rc_plan")
add_test(NAME rc_plan.views_empty_cloud
         COMMAND ${ROPECAGE_BASH} -c "d=${CMAKE_CURRENT_BINARY_DIR}/rc_plan/views_empty; mkdir -p $d; \
printf 'VERSION .7\\nFIELDS x y z\\nSIZE 4 4 4\\nTYPE F F F\\nCOUNT 1 1 1\\nWIDTH 0\\nHEIGHT 1\\nVIEWPOINT 0 0 0 1 0 0 0\\nPOINTS 0\\nDATA ascii\\n' > $d/e.pcd; \
$<TARGET_FILE:rc-plan> $d/e.pcd --out $d/r.json 2>&1; echo exit=$?")
set_tests_properties(rc_plan.views_empty_cloud PROPERTIES TIMEOUT 120 PASS_REGULAR_EXPRESSION "exit=2" LABELS "integration;rc_plan")

# Bad input to the LCM tools: clear errors and exit code 2, nothing sent.
if(ROPECAGE_BUILD_LCM)
  add_test(NAME lcm_tools.bad_input
           COMMAND ${ROPECAGE_BASH} -c "d=${CMAKE_CURRENT_BINARY_DIR}/lcm_tools; mkdir -p $d; \
printf 'stages:\\n  rc-nothing: {}\\n' > $d/p.yaml; \
$<TARGET_FILE:rc-launch> $d/p.yaml 2>&1; echo launch=$?; \
printf 'stages:\\n  rc-rings: {}\\nchannels:\\n  meshes: M\\n' > $d/q.yaml; \
$<TARGET_FILE:rc-rings> --config $d/q.yaml 2>&1; echo rings=$?; \
printf 'OFF\\n3 1 0\\n0 0 0\\n1 0 0\\n0 1 nan\\n3 0 1 2\\n' > $d/bad.off; \
$<TARGET_FILE:rc-source> --mesh $d/bad.off 2>&1; echo source=$?; \
$<TARGET_FILE:rc-source> 2>&1; echo source_none=$?")
  set_tests_properties(lcm_tools.bad_input PROPERTIES TIMEOUT 60 LABELS "lcm"
    PASS_REGULAR_EXPRESSION "has no executable.*launch=2.*unknown channel 'channels.meshes'.*rings=2.*non-finite coordinate.*source=2.*--mesh, --cloud or --simulate.*source_none=2")
endif()

# The result page (issue 14) in a real browser: headless Chromium loads every
# generated page; console errors, blank screenshots and drawn counts that differ
# from result.json fail (tests/report_check.py). Skipped (77) without Chromium.
find_program(ROPECAGE_PYTHON3 python3)
if(ROPECAGE_PYTHON3)
  set(REPORT_CASES rings_and_grasps waists_no_accepted hidden_ring small_rings empty no_grasps views two_components no_browser
                   checker_counts checker_console checker_blank checker_network)
  if(ROPECAGE_BUILD_LCM)
    list(APPEND REPORT_CASES collect)
  endif()
  foreach(case IN LISTS REPORT_CASES)
    add_test(NAME report.${case}
             COMMAND ${ROPECAGE_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/report_browser.sh ${case} $<TARGET_FILE_DIR:rc-plan>
                     ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/report/${case})
    set_tests_properties(report.${case} PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77 LABELS "integration;report"
                         PASS_REGULAR_EXPRESSION "report-browser \\[${case}\\]: OK")
  endforeach()
  if(ROPECAGE_BUILD_LCM)
    set_tests_properties(report.collect PROPERTIES RUN_SERIAL TRUE LABELS "integration;report;lcm")
  endif()
else()
  message(WARNING "python3 not found: the browser tests of the result page are not registered")
endif()

# Issue 10: whole scenes — the real milk scene gives one entry per object (>= 3 of 10-45 cm),
# --object selects; a frame with no plane, only a plane, an empty workspace or a cluster too small
# exits 2 with the scene's exact message.
add_test(NAME rc_plan.scenes
         COMMAND ${ROPECAGE_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/rc_plan_scenes.sh $<TARGET_FILE:rc-plan> ${ROPECAGE_DATA_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/rc_plan/scenes)
set_tests_properties(rc_plan.scenes PROPERTIES TIMEOUT 600 PASS_REGULAR_EXPRESSION "scenes-ok" LABELS "integration;rc_plan")

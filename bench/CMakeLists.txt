# Benchmarks (not tests: no timing is asserted anywhere). Numbers go to BENCHMARKS.md.
add_executable(bench_rings bench_rings.cpp)
target_link_libraries(bench_rings PRIVATE ropecage::rings ropecage::core benchmark::benchmark)
target_compile_definitions(bench_rings PRIVATE ROPECAGE_DATA_DIR="${ROPECAGE_DATA_DIR}")

# One-shot planner run on a (subdivided) mesh: per-step times and peak memory.
add_executable(rc-bench-plan rc_bench_plan.cpp)
target_link_libraries(rc-bench-plan PRIVATE ropecage::rings ropecage::core CLI11::CLI11)

# Grasp planner (issue 3): 20 rings × 32 samples on ~89k faces, FCL collision included.
add_executable(bench_grasp bench_grasp.cpp)
target_link_libraries(bench_grasp PRIVATE ropecage::grasp ropecage::rings ropecage::core benchmark::benchmark)
target_compile_definitions(bench_grasp PRIVATE ROPECAGE_DATA_DIR="${ROPECAGE_DATA_DIR}"
                                               ROPECAGE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/configs")

# Reconstruction stage (issue 4): every Poisson back-end on the same simulated
# clouds (30k points, 3 views) → repaired mesh, with Chamfer error and step times.
add_executable(bench_reconstruct bench_reconstruct.cpp)
target_link_libraries(bench_reconstruct PRIVATE ropecage::reconstruct ropecage::sensing ropecage::core ropecage::testing benchmark::benchmark)

# Result page and PNG (issue 14): rc-plan --html / --png on a planned mesh, page and browser timed apart.
add_executable(rc-bench-report rc_bench_report.cpp)
target_link_libraries(rc-bench-report PRIVATE ropecage::plan ropecage::report CLI11::CLI11 spdlog::spdlog)

# Issue 12's "shortest of its class to 0.1 %": the planner's linked rings
# against an independent reference (loops from many shortest-path trees).
add_executable(rc-bench-classes rc_bench_classes.cpp)
target_link_libraries(rc-bench-classes PRIVATE ropecage::rings ropecage::topology ropecage::core CLI11::CLI11)

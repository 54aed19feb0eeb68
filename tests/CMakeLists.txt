include(doctest)

# One test executable per layer; every doctest case becomes its own CTest test.
function(cmgatlas_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} test_main.cpp ${T_SOURCES})
  target_link_libraries(${name} PRIVATE doctest::doctest cmgatlas::cmg ${T_LIBS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    CMGATLAS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CMGATLAS_BINARY="$<TARGET_FILE:cmgatlas>"
    CMGATLAS_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp"
    CMGATLAS_TEST_SANITIZED=$<BOOL:${CMGATLAS_SANITIZE}>)
  doctest_discover_tests(${name} PROPERTIES LABELS ${name})
endfunction()

cmgatlas_test(cmg_tests
  SOURCES cmg/array_inverse_kinematics_test.cpp cmg/attitude_test.cpp cmg/cmg_array_test.cpp cmg/envelope_test.cpp cmg/inverse_kinematics_test.cpp
          cmg/roof_array_test.cpp cmg/singular_surfaces_test.cpp cmg/three_cmg_inverse_test.cpp
  LIBS cmgatlas::cmg)
cmgatlas_test(maneuver_tests
  SOURCES maneuver/approximate_test.cpp maneuver/array_gimbal_search_test.cpp maneuver/direction_set_test.cpp
          maneuver/drive_time_test.cpp maneuver/maneuver_map_test.cpp maneuver/sphere_spline_test.cpp
          maneuver/trajectory_test.cpp
  LIBS cmgatlas::maneuver nlohmann_json::nlohmann_json)
cmgatlas_test(config_tests
  SOURCES config/scenario_fields_test.cpp config/scenario_test.cpp
  LIBS cmgatlas::config nlohmann_json::nlohmann_json)
cmgatlas_test(mesh_tests
  SOURCES mesh/array_singular_meshes_test.cpp mesh/mesh_export_test.cpp mesh/surface_meshes_test.cpp
  LIBS cmgatlas::mesh nlohmann_json::nlohmann_json)
cmgatlas_test(optimal_tests
  SOURCES optimal/optimal_test.cpp optimal/options_validation_test.cpp optimal/robustness_test.cpp
          optimal/array_optimal_test.cpp
  LIBS cmgatlas::optimal cmgatlas::atlas)
cmgatlas_test(agility_tests
  SOURCES agility/agility_model_test.cpp
  LIBS cmgatlas::agility)
cmgatlas_test(control_tests
  SOURCES control/attitude_control_test.cpp control/steering_law_test.cpp
  LIBS cmgatlas::control cmgatlas::optimal)
cmgatlas_test(eigen_axis_slew_tests
  SOURCES control/eigen_axis_slew_test.cpp
  LIBS cmgatlas::control)
cmgatlas_test(render_tests
  SOURCES render/axis_range_test.cpp render/camera_test.cpp render/figure_test.cpp render/plot2d_test.cpp
          render/print_size_test.cpp
  LIBS cmgatlas::render)
cmgatlas_test(reports_tests
  SOURCES reports/report_writers_test.cpp
  LIBS cmgatlas::reports nlohmann_json::nlohmann_json)
cmgatlas_test(io_tests
  SOURCES io/base64_test.cpp io/csv_test.cpp
  LIBS cmgatlas::io)
cmgatlas_test(app_unit_tests
  SOURCES atlas/bench/bench_test.cpp atlas/common/outputs_test.cpp atlas/common/paper_values_test.cpp
          atlas/common/text_format_test.cpp atlas/history/run_history_test.cpp atlas/maps/closed_loop_map_test.cpp
          atlas/maps/map_output_test.cpp
          atlas/maps/map_table_test.cpp atlas/maps/timemap_source_test.cpp atlas/report/report_metrics_test.cpp
          atlas/report/report_run_test.cpp atlas/report/report_text_test.cpp atlas/runner/child_process_test.cpp
          atlas/runner/output_folder_test.cpp atlas/runner/result_codec_test.cpp atlas/runner/stage_cache_test.cpp
          atlas/stages/figure_text_test.cpp atlas/stages/figures2d_test.cpp atlas/stages/meshes_test.cpp
          atlas/stages/modification_test.cpp atlas/stages/optimal_solve_test.cpp atlas/stages/plot_figure_test.cpp
          atlas/stages/point_queries_test.cpp atlas/stages/render_figure_test.cpp atlas/stages/simulation_test.cpp
          atlas/stages/timemap_surface_test.cpp
  LIBS cmgatlas::app SQLite::SQLite3)
cmgatlas_test(app_tests
  SOURCES app/agility_cli_test.cpp app/cli_test.cpp app/closed_loop_cli_test.cpp app/data_files_test.cpp app/nightly_test.cpp app/pipeline_test.cpp app/ranges_test.cpp
          app/reliability_test.cpp app/agility_figures_test.cpp
  LIBS nlohmann_json::nlohmann_json cmgatlas::render cmgatlas::atlas)
add_dependencies(app_tests cmgatlas)
cmgatlas_test(property_tests
  SOURCES app/property_test.cpp
  LIBS nlohmann_json::nlohmann_json)
add_dependencies(property_tests cmgatlas)

# The report's GLBs through an ecosystem glTF loader (three.js's GLTFLoader in Node, from tools/js): z up on glTF Y,
# translucent materials, axes, time maps from at least the approximate map's 62 directions.
add_test(NAME "gltf: the quick report's GLBs through three.js's GLTFLoader: z up, blended, axes, fine time maps"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mesh/gltf_loader_test.sh $<TARGET_FILE:cmgatlas> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/tmp)
set_tests_properties("gltf: the quick report's GLBs through three.js's GLTFLoader: z up, blended, axes, fine time maps"
                     PROPERTIES LABELS app_tests TIMEOUT 600)

# The Slurm workflow of scripts/slurm on a single-node cluster that the test starts and stops itself (Debian's
# slurm-wlm and munge, from scripts/setup.sh).
add_test(NAME "slurm: shard tasks on a cluster, a cancelled task rerun alone, the report from their maps"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/slurm_test.sh $<TARGET_FILE:cmgatlas>)
set_tests_properties("slurm: shard tasks on a cluster, a cancelled task rerun alone, the report from their maps"
                     PROPERTIES LABELS slurm_tests TIMEOUT 900)

# The property harness itself: every property case must fail against a stand-in that exits 1 for every command.
add_test(NAME "property harness: every property case fails against a binary that always exits 1"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/app/property_harness_test.sh $<TARGET_FILE:property_tests>
                 ${CMAKE_CURRENT_SOURCE_DIR}/app/always_exit1.sh ${CMAKE_CURRENT_BINARY_DIR}/tmp)
set_tests_properties("property harness: every property case fails against a binary that always exits 1"
                     PROPERTIES LABELS property_harness TIMEOUT 600)

# The report onto a full, read-only or vanishing output, a read-only cache, interrupted (SIGTERM, SIGINT, SIGKILL),
# and a cache entry that links outside the cache (mounts tmpfs folders of its own: needs root).
add_test(NAME "reliability: fault injection (full, read-only, vanished output; signals; a cache symlink attack)"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/app/fault_injection_test.sh $<TARGET_FILE:cmgatlas>)
set_tests_properties("reliability: fault injection (full, read-only, vanished output; signals; a cache symlink attack)"
                     PROPERTIES LABELS app_tests TIMEOUT 1200)

# Issue 35, acceptances 3 and 4: the Python module (python/) in the system Python gives the times of `cmgatlas
# slew-time`, and h5py and Python's csv module read the agility file and its CSV twin (tests/python).
if(TARGET cmgatlas_python)
  add_test(NAME "python: the cmgatlas module gives the times of slew-time, h5py and csv read the agility file"
           COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python/agility_module_test.py
                   $<TARGET_FILE:cmgatlas> ${CMAKE_CURRENT_BINARY_DIR}/tmp/agility_module)
  set_tests_properties("python: the cmgatlas module gives the times of slew-time, h5py and csv read the agility file"
                       PROPERTIES LABELS "python;app_tests" TIMEOUT 120
                                  ENVIRONMENT "PYTHONPATH=$<TARGET_FILE_DIR:cmgatlas_python>")
endif()

# The commit-msg hook and its installer (scripts/git): the subject rule of CONTRIBUTING.md.
add_test(NAME "commit-msg: subjects of at most 72 characters as area: what changed, the body after a blank line"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/commit_msg_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties("commit-msg: subjects of at most 72 characters as area: what changed, the body after a blank line"
                     PROPERTIES LABELS unit TIMEOUT 60)

# The manual against the binary (tests/docs): every command and flag of --help in docs/commands.md, every command line
# of README.md and docs/ known to --help and parsed, every link resolved.
add_test(NAME "docs: every --help command and flag in the manual, every manual command line parses"
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs/help_manual_test.py $<TARGET_FILE:cmgatlas>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties("docs: every --help command and flag in the manual, every manual command line parses"
                     PROPERTIES LABELS "docs;app_tests" TIMEOUT 120)

# Issue 32, acceptance 4: no control flow in src/, render/ or reports/ searches or compares the text of a message, a
# status or an outcome (tests/style: the scanner checks itself first on the branches the issue removed).
add_test(NAME "style: no control flow on a message, status or outcome string"
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/style/outcome_strings_test.py ${PROJECT_SOURCE_DIR})
set_tests_properties("style: no control flow on a message, status or outcome string" PROPERTIES LABELS unit TIMEOUT 60)

# Issue 32, acceptances 2 and 3: every function in src/, render/ and reports/ at most 60 lines, in src/app/ at most 40,
# signature to closing brace (tests/style: the scanner checks itself first on a sample of known lengths).
add_test(NAME "style: every function at most 60 lines, in src/app at most 40"
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/style/function_length_test.py ${PROJECT_SOURCE_DIR} --limit 60
                 --app-limit 40)
set_tests_properties("style: every function at most 60 lines, in src/app at most 40" PROPERTIES LABELS unit TIMEOUT 60)

# Issue 32, acceptances 2 and 3: src/app/ includes only the atlas parts' public headers, config, errors and io; no
# file outside src/atlas/ includes a part's own headers; one getenv, in io/environment.cpp (docs/architecture.md).
add_test(NAME "style: the CLI reaches the domain through the atlas parts, the environment is read once"
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/style/layering_test.py ${PROJECT_SOURCE_DIR})
set_tests_properties("style: the CLI reaches the domain through the atlas parts, the environment is read once"
                     PROPERTIES LABELS unit TIMEOUT 60)

# CTest splits a doctest name at ';': no test case may have one.
add_test(NAME "test names: no doctest TEST_CASE name holds a semicolon"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_names_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties("test names: no doctest TEST_CASE name holds a semicolon" PROPERTIES LABELS unit TIMEOUT 60)

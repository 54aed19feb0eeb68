add_library(cmgatlas_cmg STATIC
  cmg/attitude.cpp
  cmg/cmg_array.cpp
  cmg/envelope.cpp
  cmg/array_inverse_kinematics.cpp
  cmg/inverse_kinematics.cpp
  cmg/roof_array.cpp
  cmg/singular_surfaces.cpp
  cmg/three_cmg_inverse.cpp)
add_library(cmgatlas::cmg ALIAS cmgatlas_cmg)
# Another array's approximate method spends its time in ThreeCmgInverse: -O3 there (Release only) measured about 20%
# faster per direction than -O2 (bench timemap-figure), with the same T.
set_source_files_properties(cmg/three_cmg_inverse.cpp PROPERTIES COMPILE_OPTIONS "$<$<CONFIG:Release>:-O3>")
target_include_directories(cmgatlas_cmg PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cmgatlas_cmg PUBLIC Eigen3::Eigen)

add_library(cmgatlas_maneuver STATIC
  maneuver/approximate.cpp
  maneuver/array_gimbal_search.cpp
  maneuver/direction_set.cpp
  maneuver/drive_time.cpp
  maneuver/gimbal_search.cpp
  maneuver/maneuver_map.cpp
  maneuver/reference_samples.cpp
  maneuver/sphere_spline.cpp
  maneuver/trajectory.cpp)
add_library(cmgatlas::maneuver ALIAS cmgatlas_maneuver)
# The gimbal search is the approximate method's inner loop: -O3 there (Release only) measured 5-10% faster per
# direction than -O2 (bench approx), with the same T. Every other file keeps the project's -O2.
set_source_files_properties(maneuver/gimbal_search.cpp PROPERTIES COMPILE_OPTIONS "$<$<CONFIG:Release>:-O3>")
find_package(TBB REQUIRED)
target_link_libraries(cmgatlas_maneuver PUBLIC cmgatlas::cmg PRIVATE TBB::tbb Threads::Threads)

add_library(cmgatlas_io STATIC
  io/atomic_file.cpp
  io/base64.cpp
  io/beneath.cpp
  io/csv.cpp
  io/environment.cpp
  io/sha256.cpp
  io/text_file.cpp)
add_library(cmgatlas::io ALIAS cmgatlas_io)
target_include_directories(cmgatlas_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# libb64 (Debian's libb64-dev) ships neither a CMake config nor a pkg-config file.
find_path(B64_INCLUDE_DIR b64/cencode.h REQUIRED)
find_library(B64_LIBRARY b64 REQUIRED)
target_include_directories(cmgatlas_io PRIVATE ${B64_INCLUDE_DIR})
target_link_libraries(cmgatlas_io PRIVATE ${B64_LIBRARY})
# SHA-256 from OpenSSL's libcrypto (Debian's libssl-dev): the stage cache's keys and checksums.
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
target_link_libraries(cmgatlas_io PRIVATE OpenSSL::Crypto)

add_library(cmgatlas_control STATIC control/attitude_control.cpp control/eigen_axis_slew.cpp control/steering_law.cpp)
add_library(cmgatlas::control ALIAS cmgatlas_control)
target_link_libraries(cmgatlas_control PUBLIC cmgatlas::maneuver)

# The agility model for planners (slew times from a file): its own small library, with HDF5 (Debian's libhdf5-dev,
# the C library and its high-level H5LT interface) in agility/agility_file.cpp alone, so that the Python module links
# it without the rest of the project.
# (pkg-config: the project enables C++ only, and CMake's FindHDF5 compiles C to probe.)
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET hdf5)
find_library(HDF5_HL_LIBRARY NAMES hdf5_hl hdf5_serial_hl PATHS ${HDF5_LIBRARY_DIRS} REQUIRED)
add_library(cmgatlas_agility STATIC agility/agility_file.cpp agility/agility_model.cpp agility/slew_batch.cpp)
add_library(cmgatlas::agility ALIAS cmgatlas_agility)
set_target_properties(cmgatlas_agility PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(cmgatlas_agility PUBLIC cmgatlas::cmg PRIVATE cmgatlas::io ${HDF5_HL_LIBRARY} PkgConfig::HDF5)

add_library(cmgatlas_config STATIC
  config/array_config.cpp
  config/scenario.cpp
  config/scenario_toml.cpp
  config/scenario_validation.cpp)
add_library(cmgatlas::config ALIAS cmgatlas_config)
target_link_libraries(cmgatlas_config PUBLIC cmgatlas::maneuver)
# toml++ compiled into its one translation unit (scenario_toml.cpp) with std::to_chars for floats: Debian's shared
# library prints them with 17 digits (0.05 as 0.050000000000000003). Both read back exactly; this one reads as written.
find_package(tomlplusplus REQUIRED)
target_compile_definitions(cmgatlas_config PRIVATE TOML_HEADER_ONLY=1 TOML_FLOAT_CHARCONV=1)

find_package(CGAL REQUIRED)
find_package(assimp REQUIRED)
add_library(cmgatlas_mesh STATIC
  mesh/array_singular_meshes.cpp
  mesh/colormap.cpp
  mesh/mesh_cgal.cpp
  mesh/mesh_data.cpp
  mesh/mesh_export_assimp.cpp
  mesh/ply_writer.cpp
  mesh/vtp_writer.cpp
  mesh/surface_meshes.cpp)
add_library(cmgatlas::mesh ALIAS cmgatlas_mesh)
target_link_libraries(cmgatlas_mesh
  PUBLIC cmgatlas::maneuver
  PRIVATE CGAL::CGAL assimp::assimp nlohmann_json::nlohmann_json)


pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
add_library(cmgatlas_optimal STATIC
  optimal/double_integrator.cpp
  optimal/ipopt_solver.cpp
  optimal/nlp.cpp
  optimal/options_validation.cpp
  optimal/random_maneuvers.cpp
  optimal/rest_to_rest_estimate.cpp
  optimal/time_optimal.cpp
  optimal/time_optimal_problem.cpp
  optimal/trajectory_modification.cpp
  optimal/verification.cpp)
add_library(cmgatlas::optimal ALIAS cmgatlas_optimal)
target_link_libraries(cmgatlas_optimal PUBLIC cmgatlas::maneuver)
# IPOPT's flags (-DHAVE_CSTDDEF, which the 3.11 headers need) apply to its one translation unit only.
set_source_files_properties(optimal/ipopt_solver.cpp PROPERTIES COMPILE_OPTIONS "${IPOPT_CFLAGS_OTHER}")
target_include_directories(cmgatlas_optimal PRIVATE ${IPOPT_INCLUDE_DIRS})
target_link_libraries(cmgatlas_optimal PRIVATE PkgConfig::IPOPT)

embed_text_file(published_values_cpp "${PROJECT_SOURCE_DIR}/assets/paper/published_values.json" published_values_json)
# What this build is (the source hash of the stage cache keys, the commit of the run history), written at build time
# and rewritten only when it changes (cmake/build_info.cmake).
set(CMGATLAS_LIBRARY_VERSIONS "Eigen ${Eigen3_VERSION}, CGAL ${CGAL_VERSION}, assimp ${assimp_VERSION}, IPOPT ${IPOPT_VERSION}, toml++ ${tomlplusplus_VERSION}, nlohmann_json ${nlohmann_json_VERSION}")
string(TOUPPER "${CMAKE_BUILD_TYPE}" build_type_upper)
get_directory_property(cmgatlas_compile_options COMPILE_OPTIONS)
set(build_configuration "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}|${CMAKE_BUILD_TYPE}|${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${build_type_upper}}|${cmgatlas_compile_options}|sanitize=${CMGATLAS_SANITIZE} fuzz=${CMGATLAS_FUZZ}|${CMGATLAS_LIBRARY_VERSIONS}")
string(REPLACE ";" " " build_configuration "${build_configuration}")
set(build_info_cpp "${PROJECT_BINARY_DIR}/generated/build_info.cpp")
add_custom_target(cmgatlas_build_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_ROOT=${PROJECT_SOURCE_DIR} "-DSOURCE_DIRS=src|render|reports|assets|cmake"
          "-DCONFIGURATION=${build_configuration}" -DOUT=${build_info_cpp} -P ${PROJECT_SOURCE_DIR}/cmake/build_info.cmake
  BYPRODUCTS ${build_info_cpp}
  VERBATIM)
# The atlas layer: the pipeline's typed stages, shared by the CLI commands and the report.
add_library(cmgatlas_atlas STATIC
  ${build_info_cpp}
  atlas/agility/agility_compute.cpp
  atlas/bench/approx_bench.cpp
  atlas/bench/closed_loop_bench.cpp
  atlas/bench/bench_support.cpp
  atlas/bench/optimal_bench.cpp
  atlas/bench/render_bench.cpp
  atlas/bench/robust_bench.cpp
  atlas/bench/slew_time_bench.cpp
  atlas/bench/timemap_figure_bench.cpp
  atlas/common/machine.cpp
  atlas/common/outputs.cpp
  atlas/common/paper_values.cpp
  atlas/common/text_format.cpp
  atlas/history/run_history.cpp
  atlas/maps/closed_loop_map.cpp
  atlas/maps/closed_loop_table.cpp
  atlas/maps/map_compute.cpp
  atlas/maps/map_import.cpp
  atlas/maps/map_output.cpp
  atlas/maps/map_table.cpp
  atlas/maps/optimal_map.cpp
  atlas/maps/timemap_source.cpp
  atlas/report/report_agility.cpp
  atlas/report/report_figures.cpp
  atlas/report/report_history.cpp
  atlas/report/report_laws.cpp
  atlas/report/report_metrics.cpp
  atlas/report/report_model_builder.cpp
  atlas/report/report_pipeline.cpp
  atlas/report/report_run.cpp
  atlas/report/report_text.cpp
  atlas/runner/child_process.cpp
  atlas/runner/interrupt.cpp
  atlas/runner/output_folder.cpp
  atlas/runner/result_codec.cpp
  atlas/runner/stage_cache.cpp
  atlas/runner/stage_runner.cpp
  atlas/stages/agility_figures.cpp
  atlas/stages/figures.cpp
  atlas/stages/meshes.cpp
  atlas/stages/modification.cpp
  atlas/stages/optimal_solve.cpp
  atlas/stages/plot_figure.cpp
  atlas/stages/point_queries.cpp
  atlas/stages/render_figure.cpp
  atlas/stages/simulation.cpp
  atlas/stages/timemap_surface.cpp
  ${published_values_cpp})
add_library(cmgatlas::atlas ALIAS cmgatlas_atlas)
add_dependencies(cmgatlas_atlas cmgatlas_build_info)
# SQLite (Debian's libsqlite3-dev; found at the top level) for the run history, in atlas/history/run_history.cpp only.
target_link_libraries(cmgatlas_atlas PRIVATE SQLite::SQLite3)
target_link_libraries(cmgatlas_atlas PUBLIC cmgatlas::io cmgatlas::config cmgatlas::maneuver cmgatlas::mesh cmgatlas::optimal cmgatlas::control cmgatlas::agility cmgatlas::render cmgatlas::reports cmgatlas::version nlohmann_json::nlohmann_json)

add_library(cmgatlas_app STATIC
  app/agility_command.cpp
  app/arguments.cpp
  app/bench_command.cpp
  app/bench_robust.cpp
  app/cache_command.cpp
  app/cli.cpp
  app/config_command.cpp
  app/envelope_command.cpp
  app/flag_messages.cpp
  app/maneuver_command.cpp
  app/map_command.cpp
  app/merge_command.cpp
  app/mesh_command.cpp
  app/modify_command.cpp
  app/optimal_command.cpp
  app/plot_command.cpp
  app/progress.cpp
  app/render_command.cpp
  app/report_command.cpp
  app/simulate_command.cpp)
add_library(cmgatlas::app ALIAS cmgatlas_app)
target_link_libraries(cmgatlas_app PUBLIC cmgatlas::atlas cxxopts::cxxopts)

# The report's metadata names the library versions (found at configure time, above).
set_source_files_properties(atlas/report/report_model_builder.cpp atlas/report/report_text.cpp PROPERTIES COMPILE_DEFINITIONS
  "CMGATLAS_LIBRARY_VERSIONS=\"${CMGATLAS_LIBRARY_VERSIONS}\";CMGATLAS_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\"")

add_executable(cmgatlas app/main.cpp)
target_link_libraries(cmgatlas PRIVATE cmgatlas::app)
set_target_properties(cmgatlas PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

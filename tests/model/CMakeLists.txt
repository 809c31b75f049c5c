apverify_test(model_test
  SOURCES robot_model_test.cc description_test.cc
  LIBS apverify_model SimTKsimbody SimTKmath SimTKcommon)
target_compile_definitions(model_test PRIVATE APVERIFY_DATA_DIR="${APVERIFY_DATA_DIR}")
apverify_simbody_sources(robot_model_test.cc)
# The fast dynamics against the straightforward form they replaced, bit for bit.
apverify_test(dynamics_identity_test
  SOURCES dynamics_identity_test.cc dynamics_reference.cc LIBS apverify_model)
# The recursive forward dynamics by hand and against the mass matrix's solve.
apverify_test(forward_dynamics_test SOURCES forward_dynamics_test.cc LIBS apverify_model)
target_compile_definitions(forward_dynamics_test PRIVATE
  APVERIFY_SHARED_ROBOTS_DIR="${CMAKE_SOURCE_DIR}/../shared/robots")
apverify_test(proximity_test SOURCES proximity_test.cc LIBS apverify_model)
apverify_test(proximity_alloc_test SOURCES proximity_alloc_test.cc LIBS apverify_model
  apverify_counting_allocator)
# Robot import and export: mesh files, URDF and SRDF, the YAML and URDF writers.
apverify_test(robot_import_test
  SOURCES mesh_io_test.cc urdf_import_test.cc urdf_errors_test.cc robot_source_test.cc
    robot_block_test.cc
  LIBS apverify_model)
apverify_test(robot_export_test SOURCES robot_export_test.cc LIBS apverify_model)
# The UR5 of the public collection beside the repository (tests only; skipped
# when it is not there).
apverify_test(ur5_import_test SOURCES ur5_import_test.cc LIBS apverify_model tinyxml2::tinyxml2)
target_compile_definitions(ur5_import_test PRIVATE
  APVERIFY_SHARED_ROBOTS_DIR="${CMAKE_SOURCE_DIR}/../shared/robots")
# Hostile inputs (issue 15): bounds, YAML limits, special and huge files.
apverify_test(model_input_limits_test SOURCES input_limits_test.cc LIBS apverify_model)
apverify_test(model_mesh_findings_test SOURCES mesh_findings_test.cc LIBS apverify_model)
# The body-frame terms that the verified enclosures evaluate in intervals
# (model/frame_dynamics.h), in double against RobotModel's and against
# central differences.
apverify_test(frame_dynamics_test SOURCES frame_dynamics_test.cc LIBS apverify_model)
target_compile_definitions(frame_dynamics_test PRIVATE
  APVERIFY_SHARED_ROBOTS_DIR="${CMAKE_SOURCE_DIR}/../shared/robots")

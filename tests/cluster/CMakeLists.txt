# Tests of cluster/: the split of runs over processes and what travels as bytes (GoogleTest, no
# MPI), and subfdc-mpi under mpirun against subfdc (mpi_test.py, where MPI was found).
file(GLOB CLUSTER_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
subfdc_add_gtest(cluster_tests SOURCES ${CLUSTER_TEST_SOURCES} LIBS subfdc_cluster)

# 33 mpirun jobs of 2 to 23 short runs each (campaigns) or of 30 runs of 150 s (calibrate and
# evaluate), about 1 s of MPI start-up apiece, and small calibrations: 59 s at load 7.8 on 2
# cores (the 12 calibrate and evaluate jobs: 26 s of it). Not registered without MPI.
if(TARGET subfdc-mpi AND TARGET subfdc AND MPIEXEC_EXECUTABLE)
  add_test(NAME cluster.mpi_matches_subfdc
           COMMAND ${SUBFDC_SCIPY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/mpi_test.py
                   ${MPIEXEC_EXECUTABLE} $<TARGET_FILE:subfdc-mpi> $<TARGET_FILE:subfdc>)
  set_tests_properties(cluster.mpi_matches_subfdc PROPERTIES TIMEOUT 300 LABELS mpi)
endif()

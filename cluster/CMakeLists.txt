# cluster: subfdc's campaign, calibrate and evaluate commands over the processes of an MPI job
# (subfdc-mpi). subfdc_cluster -- the split of runs over processes, and campaign runs,
# calibration runs and fits and evaluation shares as bytes -- knows nothing of MPI.
# subfdc_mpi.cpp is the only code that calls MPI; it is built where CMake finds MPI (FindMPI), so
# a build without MPI still has every other target.
add_library(subfdc_cluster STATIC run_partition.cpp byte_codec.cpp campaign_run_codec.cpp
                                  calibration_codec.cpp)
target_include_directories(subfdc_cluster PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(subfdc_cluster PUBLIC subfdc_experiment PRIVATE subfdc_warnings)

if(MPI_CXX_FOUND AND TARGET subfdc_cli)
  add_executable(subfdc-mpi subfdc_mpi.cpp)
  target_link_libraries(subfdc-mpi PRIVATE subfdc_cluster subfdc_cli MPI::MPI_CXX subfdc_warnings)
  install(TARGETS subfdc-mpi RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

# experiment: the paper's experiment over sim and detect -- one run with detection, and the
# campaigns (fault-time sweeps, parameter studies, noise studies). No HTTP, no JSON, no MPI
# (cluster/ spreads a campaign over processes through CampaignOptions::only_runs).
file(GLOB EXPERIMENT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(subfdc_experiment STATIC ${EXPERIMENT_SOURCES})
target_include_directories(subfdc_experiment PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(subfdc_experiment PUBLIC subfdc_sim subfdc_detect subfdc_render Threads::Threads
                      PRIVATE subfdc_warnings)

add_library(fbmr_simulate
  kinematic/kinematic_field.cpp
  output/output_schedule.cpp
  simulate_stage.cpp
)
target_link_libraries(fbmr_simulate PUBLIC fbmr_common PRIVATE OpenMP::OpenMP_CXX)
fbmr_warnings(fbmr_simulate)

add_executable(simulate main.cpp)
target_link_libraries(simulate PRIVATE fbmr_simulate)
fbmr_warnings(simulate)

add_library(fbmr_average
  averager_state.cpp
  averaging_methods.cpp
  average_file.cpp
  average_merge.cpp
  average_stage.cpp
)
target_link_libraries(fbmr_average PUBLIC fbmr_common PRIVATE OpenMP::OpenMP_CXX)
fbmr_warnings(fbmr_average)

add_executable(average main.cpp)
target_link_libraries(average PRIVATE fbmr_average)
fbmr_warnings(average)

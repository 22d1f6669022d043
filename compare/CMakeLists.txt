add_library(fbmr_compare
  map_difference.cpp
  compare_stage.cpp
)
target_link_libraries(fbmr_compare PUBLIC fbmr_common)
target_compile_definitions(fbmr_compare PRIVATE
  FBMR_FIGURES_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/figures.py"
  FBMR_PYTHON="/usr/bin/python3")
fbmr_warnings(fbmr_compare)

add_executable(compare main.cpp)
target_link_libraries(compare PRIVATE fbmr_compare)
fbmr_warnings(compare)

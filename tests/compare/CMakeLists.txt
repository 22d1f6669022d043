add_test(NAME compare_figures COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/compare/figures_test.py ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
add_test(NAME compare_table COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/compare/compare_table_test.py ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
fbmr_add_gtest(NAME map_difference_test SOURCES map_difference_test.cpp LIBS fbmr_compare)

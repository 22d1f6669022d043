add_test(NAME compare_figures COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/compare/figures_test.py ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})

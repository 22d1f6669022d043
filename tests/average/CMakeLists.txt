# tests of average/ (added below)
fbmr_add_gtest(NAME averaging_methods_test SOURCES averaging_methods_test.cpp LIBS fbmr_average OpenMP::OpenMP_CXX)
fbmr_add_script_test(NAME average_pipeline_merge SCRIPT tests/average/merge_test.sh TIMEOUT 240)
fbmr_add_gtest(NAME averager_state_test SOURCES averager_state_test.cpp LIBS fbmr_average OpenMP::OpenMP_CXX)

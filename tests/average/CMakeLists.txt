# tests of average/ (added below)
fbmr_add_gtest(NAME averaging_methods_test SOURCES averaging_methods_test.cpp LIBS fbmr_average OpenMP::OpenMP_CXX)
fbmr_add_gtest(NAME averager_state_test SOURCES averager_state_test.cpp LIBS fbmr_average OpenMP::OpenMP_CXX)

# tests of simulate/ (added below)
fbmr_add_gtest(NAME kinematic_field_test SOURCES kinematic/kinematic_field_test.cpp LIBS fbmr_simulate)
fbmr_add_gtest(NAME output_schedule_test SOURCES output/output_schedule_test.cpp LIBS fbmr_simulate)
add_subdirectory(dem)

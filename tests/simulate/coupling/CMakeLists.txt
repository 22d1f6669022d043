# Gas-particle coupling with particles held still (docs/physics.md 5.6; hazards 9, 10, 12, 16, 19).
fbmr_add_gtest(NAME coupling_fluid_coupling_test SOURCES fluid_coupling_test.cpp LIBS fbmr_coupling OpenMP::OpenMP_CXX TIMEOUT 300)
fbmr_add_gtest(NAME coupling_axis_crossing_test SOURCES axis_crossing_test.cpp LIBS fbmr_coupling fbmr_dem OpenMP::OpenMP_CXX TIMEOUT 300)

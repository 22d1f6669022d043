# Gas-particle coupling with particles held still (docs/physics.md 5.6; hazards 9, 10, 12, 16, 19).
fbmr_add_gtest(NAME coupling_fluid_coupling_test SOURCES fluid_coupling_test.cpp LIBS fbmr_coupling OpenMP::OpenMP_CXX TIMEOUT 300)

# Gas-phase building blocks (docs/physics.md 4, 5.5, 7; hazards 7, 8, 18, 19, 22, 25, 26).
fbmr_add_gtest(NAME fluid_drag_laws_test SOURCES drag/drag_laws_test.cpp LIBS fbmr_fluid TIMEOUT 60)
fbmr_add_gtest(NAME fluid_fluidisation_test SOURCES drag/fluidisation_test.cpp LIBS fbmr_fluid TIMEOUT 60)
fbmr_add_gtest(NAME fluid_gas_properties_test SOURCES gas_properties_test.cpp LIBS fbmr_fluid TIMEOUT 60)
fbmr_add_gtest(NAME fluid_cylindrical_grid_test SOURCES cylindrical_grid_test.cpp LIBS fbmr_fluid TIMEOUT 60)
fbmr_add_gtest(NAME fluid_voidage_test SOURCES voidage_test.cpp LIBS fbmr_fluid OpenMP::OpenMP_CXX TIMEOUT 60)
fbmr_add_gtest(NAME fluid_voidage_continuity_test SOURCES voidage_continuity_test.cpp LIBS fbmr_fluid OpenMP::OpenMP_CXX TIMEOUT 60)
fbmr_add_gtest(NAME fluid_gas_solver_test SOURCES gas_solver_test.cpp LIBS fbmr_fluid TIMEOUT 120)
fbmr_add_gtest(NAME fluid_voidage_grid_test SOURCES voidage_grid_test.cpp LIBS fbmr_fluid OpenMP::OpenMP_CXX TIMEOUT 60)

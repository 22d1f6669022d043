# DEM tests (docs/physics.md 11): analytic collisions, walls, rolling, packing, restart, threads, SIMD lanes.
fbmr_add_gtest(NAME dem_collision_test SOURCES collision_test.cpp LIBS fbmr_dem)
fbmr_add_gtest(NAME dem_impact_test SOURCES impact_test.cpp LIBS fbmr_dem)
fbmr_add_gtest(NAME dem_wall_test SOURCES wall_test.cpp LIBS fbmr_dem)
fbmr_add_gtest(NAME dem_system_test SOURCES system_test.cpp LIBS fbmr_dem fbmr_simulate)
fbmr_add_gtest(NAME dem_contact_law_test SOURCES contact_law_test.cpp LIBS fbmr_dem)
fbmr_add_gtest(NAME dem_tangential_stability_test SOURCES tangential_stability_test.cpp LIBS fbmr_dem)
fbmr_add_gtest(NAME dem_lanes_test SOURCES lanes_test.cpp LIBS fbmr_dem)
fbmr_add_gtest(NAME dem_wall_force_test SOURCES wall_force_test.cpp LIBS fbmr_dem)
fbmr_add_gtest(NAME dem_state_validation_test SOURCES state_validation_test.cpp LIBS fbmr_dem)
fbmr_add_gtest(NAME dem_pair_schedule_test SOURCES pair_schedule_test.cpp LIBS fbmr_dem)
fbmr_add_gtest(NAME dem_bed_energy_test SOURCES bed_energy_test.cpp LIBS fbmr_dem LABELS long TIMEOUT 1800)
# GNU function multiversioning (target_clones) is what picks the AVX2 pair kernel and AB3 update.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_test(NAME dem_pair_kernel_clones
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/pair_kernel_clones_test.sh $<TARGET_FILE:fbmr_dem>)
  add_test(NAME dem_ab3_update_simd
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ab3_update_simd_test.sh $<TARGET_FILE:fbmr_dem>)
endif()

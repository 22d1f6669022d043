add_library(fbmr_dem
  dem/contact/contact_laws.cpp
  dem/contact_forces.cpp
  dem/contact_time_step.cpp
  dem/dem_config.cpp
  dem/dem_system.cpp
  dem/neighbour_list.cpp
  dem/packing.cpp
  dem/pair_kernel.cpp
  dem/pair_schedule.cpp
  dem/particle_state.cpp
  dem/state_file.cpp
  dem/state_validation.cpp
  particle_sizes.cpp
)
target_link_libraries(fbmr_dem PUBLIC fbmr_common OpenMP::OpenMP_CXX)
fbmr_warnings(fbmr_dem)
# sqrt without the errno check (nothing reads errno): the pair kernel's square roots vectorise.
target_compile_options(fbmr_dem PRIVATE -fno-math-errno)

add_library(fbmr_simulate
  consulted_keys.cpp
  kinematic/kinematic_field.cpp
  frame_fields.cpp
  output/frame_diagnostics.cpp
  output/output_schedule.cpp
  run_dem.cpp
  run_dem_loop.cpp
  run_dem_loop_checkpoint.cpp
  run_kinematic.cpp
  simulate_stage.cpp
  stage_outputs.cpp
)
target_link_libraries(fbmr_simulate PUBLIC fbmr_common fbmr_dem fbmr_coupling PRIVATE OpenMP::OpenMP_CXX)
fbmr_warnings(fbmr_simulate)

add_executable(simulate main.cpp)
target_link_libraries(simulate PRIVATE fbmr_simulate)
fbmr_warnings(simulate)

# Gas-phase building blocks: drag laws and their registry, gas properties, the
# constant-volume cylindrical grid and the particle-cell voidage weights.
add_library(fbmr_fluid
  fluid/acoustic_courant.cpp
  fluid/cell_corners.cpp
  fluid/cylindrical_grid.cpp
  fluid/drag/drag_laws.cpp
  fluid/drag/fluidisation.cpp
  fluid/drag/register_drag_laws.cpp
  fluid/gas_config.cpp
  fluid/gas_faces.cpp
  fluid/gas_fluxes.cpp
  fluid/gas_properties.cpp
  fluid/gas_solver.cpp
  fluid/gas_state.cpp
  fluid/least_squares_stencils.cpp
  fluid/outlet_boundary.cpp
  fluid/voidage.cpp
  fluid/voidage_grid.cpp
)
target_link_libraries(fbmr_fluid PUBLIC fbmr_common PRIVATE OpenMP::OpenMP_CXX Eigen3::Eigen)
fbmr_warnings(fbmr_fluid)

# Two-way gas-particle coupling: the gas solver as a DEM external force.
add_library(fbmr_coupling coupling/drag_exchange.cpp coupling/fluid_coupling.cpp coupling/fluid_coupling_checkpoint.cpp)
target_link_libraries(fbmr_coupling PUBLIC fbmr_dem fbmr_fluid PRIVATE OpenMP::OpenMP_CXX)
fbmr_warnings(fbmr_coupling)

# The solver library: one static library, includes rooted at this folder.
add_library(gouge_solver STATIC
    core/particles.cpp
    core/stop.cpp
    neighbor/pair_list.cpp
    neighbor/spatial_order.cpp
    contact/bonds.cpp
    contact/force_field.cpp
    integrate/integrator.cpp
    boundary/boundary_set.cpp
    observe/observables.cpp
    observe/contact_groups.cpp
    engine/simulation.cpp
    engine/runner.cpp
    io/json_reader.cpp
    io/particle_file.cpp
    io/scene_loader.cpp
    io/cost_guard.cpp
    io/drive_reader.cpp
    io/material_reader.cpp
    io/xdmf.cpp
    io/hdf5.cpp
    io/run_file.cpp
    io/inspect.cpp
    scene/lattice_gas.cpp
    scene/space_filling.cpp
    scene/sheared_layer.cpp
    domain/slabs.cpp
    domain/ordered_gather.cpp
    domain/subdomain.cpp
    domain/ghost_exchange.cpp
    domain/slab_partition.cpp
    domain/mpi_session.cpp
    domain/traffic.cpp
)
target_include_directories(gouge_solver PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(gouge_solver SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(gouge_solver
    PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX MPI::MPI_CXX
           ${HDF5_C_LIBRARIES}
    PRIVATE gouge_warnings)
# Eigen stays scalar: its arithmetic is then the same whatever -march says (the solver's own SIMD
# loops do the vector work), and GCC 12's AVX-512 headers raise no false warnings inside Eigen.
target_compile_definitions(gouge_solver PUBLIC EIGEN_DONT_PARALLELIZE EIGEN_DONT_VECTORIZE)
# The provenance strings go to the one file that writes them: a new commit then recompiles one
# file, not the whole solver.
set_source_files_properties(io/run_file.cpp PROPERTIES
    COMPILE_DEFINITIONS "GOUGE_VERSION=\"${PROJECT_VERSION}\";GOUGE_GIT_HASH=\"${GOUGE_GIT_HASH}\"")

add_executable(dem app/dem.cpp)
target_link_libraries(dem PRIVATE gouge_solver CLI11::CLI11 gouge_warnings)
set_target_properties(dem PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

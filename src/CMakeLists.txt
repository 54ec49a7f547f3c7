# The sempp library: everything below the command line.
add_library(sempp
  sempp/core/error.cpp
  sempp/core/element_store.cpp
  sempp/potentials/potentials.cpp
  sempp/forces/pair_table.cpp
  sempp/forces/forces.cpp
  sempp/neighbors/cell_grid.cpp
  sempp/neighbors/verlet_list.cpp
  sempp/integrate/brownian.cpp
  sempp/sim/engine.cpp
  sempp/sim/initial_state.cpp
)
target_include_directories(sempp PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(sempp SYSTEM PUBLIC ${RANDOM123_INCLUDE_DIR})
target_link_libraries(sempp PUBLIC OpenMP::OpenMP_CXX sempp_options mvec)
target_compile_definitions(sempp PUBLIC SEMPP_VERSION="${PROJECT_VERSION}")

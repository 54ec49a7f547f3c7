# The sempp library: everything below the command line.
add_library(sempp
  sempp/core/error.cpp
  sempp/core/element_store.cpp
  sempp/potentials/potentials.cpp
  sempp/potentials/pair_table.cpp
  sempp/forces/forces.cpp
  sempp/forces/stability.cpp
  sempp/neighbors/cell_grid.cpp
  sempp/neighbors/verlet_list.cpp
  sempp/integrate/brownian.cpp
  sempp/cell/anatomy.cpp
  sempp/cell/remodeling.cpp
  sempp/cell/cycle.cpp
  sempp/signaling/juxtacrine.cpp
  sempp/signaling/contacts.cpp
  sempp/rheology/plates.cpp
  sempp/sim/engine.cpp
  sempp/sim/guards.cpp
  sempp/sim/initial_state.cpp
  sempp/sim/schema.cpp
  sempp/sim/scenario_schema.cpp
  sempp/sim/process.cpp
  sempp/sim/processes/growth.cpp
  sempp/sim/processes/anatomy.cpp
  sempp/sim/processes/remodeling.cpp
  sempp/sim/processes/common.cpp
  sempp/sim/processes/cell_cycle.cpp
  sempp/sim/processes/juxtacrine.cpp
  sempp/sim/processes/creep.cpp
  sempp/sim/memory_estimate.cpp
  sempp/sim/simulation.cpp
)
target_include_directories(sempp PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(sempp SYSTEM PUBLIC ${RANDOM123_INCLUDE_DIR})
# xsimd is header-only; Debian's CMake target also names xtl, which sempp does not use.
target_include_directories(sempp SYSTEM PUBLIC $<TARGET_PROPERTY:xsimd,INTERFACE_INCLUDE_DIRECTORIES>)
target_link_libraries(sempp PUBLIC OpenMP::OpenMP_CXX sempp_options PRIVATE Eigen3::Eigen)
target_compile_definitions(sempp PUBLIC SEMPP_VERSION="${PROJECT_VERSION}")

# File formats and output: scenario files, frames, tables, checkpoints.
add_library(sempp_io
  sempp/io/units.cpp
  sempp/io/scenario_file.cpp
  sempp/io/files.cpp
  sempp/io/vtk.cpp
  sempp/io/checkpoint.cpp
  sempp/io/run.cpp
  sempp/io/frame_reader.cpp
  sempp/io/ensemble.cpp
  sempp/io/lammps_data.cpp
)
target_link_libraries(sempp_io PUBLIC sempp tomlplusplus::tomlplusplus ZLIB::ZLIB nlohmann_json::nlohmann_json)

# Eigen's AVX-512 code trips a false -Wmaybe-uninitialized in GCC 12's intrinsic headers.
set_source_files_properties(sempp/cell/anatomy.cpp PROPERTIES COMPILE_OPTIONS $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)

# Snapshots of frames (Cairo) and the interactive page of `sempp view`, whose HTML template is
# embedded at build time as a byte array (generated/sempp/viz/view_template.inc).
set(view_template ${CMAKE_CURRENT_SOURCE_DIR}/sempp/viz/view_template.html)
set(view_template_inc ${CMAKE_CURRENT_BINARY_DIR}/generated/sempp/viz/view_template.inc)
add_custom_command(OUTPUT ${view_template_inc}
                   COMMAND ${CMAKE_COMMAND} -DIN=${view_template} -DOUT=${view_template_inc} -DNAME=kViewTemplate
                           -P ${PROJECT_SOURCE_DIR}/cmake/EmbedFile.cmake
                   DEPENDS ${view_template} ${PROJECT_SOURCE_DIR}/cmake/EmbedFile.cmake
                   COMMENT "Embedding view_template.html")
add_library(sempp_viz sempp/viz/render.cpp sempp/viz/view.cpp ${view_template_inc})
target_include_directories(sempp_viz PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(sempp_viz PUBLIC sempp_io PRIVATE PkgConfig::CAIRO ZLIB::ZLIB nlohmann_json::nlohmann_json)

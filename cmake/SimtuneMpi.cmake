# The MPI trial executor (core/src/exec/mpi_executor.cpp): built into libsimtune when SIMTUNE_MPI is ON
# and Boost.MPI with an MPI implementation is found (Debian: libboost-mpi-dev, libopenmpi-dev,
# openmpi-bin). Without them simtune builds as before and runs trials on threads only.
# Included at the end of core/CMakeLists.txt.
if(NOT SIMTUNE_MPI)
  message(STATUS "simtune: MPI executor disabled (SIMTUNE_MPI=OFF)")
  return()
endif()
find_package(MPI QUIET COMPONENTS CXX)
find_package(Boost QUIET COMPONENTS mpi serialization)
if(NOT MPI_CXX_FOUND OR NOT TARGET Boost::mpi)
  message(STATUS "simtune: MPI executor not built (needs MPI and Boost.MPI: install "
                 "libopenmpi-dev openmpi-bin libboost-mpi-dev)")
  set(SIMTUNE_HAVE_MPI OFF CACHE INTERNAL "")
  return()
endif()
find_program(SIMTUNE_MPIEXEC NAMES mpirun mpiexec HINTS ${MPIEXEC_EXECUTABLE})
message(STATUS "simtune: MPI executor enabled (MPI ${MPI_CXX_VERSION}, Boost.MPI ${Boost_VERSION})")
set(SIMTUNE_HAVE_MPI ON CACHE INTERNAL "")
target_link_libraries(simtune_core PRIVATE Boost::mpi MPI::MPI_CXX)
target_compile_definitions(simtune_core PUBLIC $<BUILD_INTERFACE:SIMTUNE_HAVE_MPI>)

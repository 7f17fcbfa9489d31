# Finds Repose's dependencies and checks that Kokkos has the backends the build asks for.

find_package(Kokkos 3.4 REQUIRED)
set(REPOSE_KOKKOS_BACKENDS "")
foreach(backend SERIAL OPENMP CUDA HIP THREADS)
  if(Kokkos_ENABLE_${backend})
    list(APPEND REPOSE_KOKKOS_BACKENDS ${backend})
  endif()
endforeach()
message(STATUS "Repose: Kokkos ${Kokkos_VERSION} from ${Kokkos_DIR}, backends: ${REPOSE_KOKKOS_BACKENDS}")

# Debian's libtrilinos-kokkos-dev is a Serial-only Kokkos: usable, but it is not the OpenMP build.
if(Kokkos_DIR MATCHES "[Tt]rilinos" AND NOT Kokkos_ENABLE_OPENMP)
  message(WARNING "Repose: this Kokkos (${Kokkos_DIR}) is Debian's Trilinos build and has only the "
                  "Serial backend. Runs will use one core. For the OpenMP build run "
                  "scripts/bootstrap.sh and configure with the `openmp` preset.")
endif()
foreach(backend OPENMP CUDA)
  if(REPOSE_REQUIRE_${backend} AND NOT Kokkos_ENABLE_${backend})
    message(FATAL_ERROR "Repose: REPOSE_REQUIRE_${backend}=ON but the Kokkos found at ${Kokkos_DIR} "
                        "has only the backends: ${REPOSE_KOKKOS_BACKENDS}.\n"
                        "Either run scripts/bootstrap.sh (which builds Kokkos with OpenMP and Serial; "
                        "--cuda adds a CUDA build) and use the matching preset, or point -DKokkos_ROOT "
                        "at a Kokkos >= 3.4 built with Kokkos_ENABLE_${backend}=ON.")
  endif()
endforeach()

find_package(MPI REQUIRED COMPONENTS C)
set(HDF5_PREFER_PARALLEL ON)
find_package(HDF5 REQUIRED COMPONENTS C)
if(NOT HDF5_IS_PARALLEL)
  message(WARNING "Repose: HDF5 ${HDF5_VERSION} is not parallel; output will be written from rank 0 only")
endif()
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)

# The CPU the host code is compiled for. REPOSE_NATIVE=ON adds -march=native, which lets the
# compiler use the build machine's FMA and AVX units (the contact kernel runs about 12% faster on
# this project's AMD EPYC than with the x86-64 baseline); the binaries then run only on CPUs with
# the same instruction sets. GPU builds are left alone: nvcc and hipcc take host flags their own
# way. Results differ from a baseline build by rounding (fused multiply-adds), so chaotic runs
# follow another realization; bitwise determinism across thread counts holds within either
# build. The whole test suite passes with it. OFF by default because such binaries do not run
# on an older CPU (a cluster's compute nodes built for on its login node): build where you run,
# then turn it on (docs/performance.md, "Compiling for the build machine's CPU").
set(REPOSE_TARGET_CPU "generic")
if(REPOSE_NATIVE AND NOT Kokkos_ENABLE_CUDA AND NOT Kokkos_ENABLE_HIP AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native REPOSE_HAS_MARCH_NATIVE)
  if(REPOSE_HAS_MARCH_NATIVE)
    add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-march=native>)
    set(REPOSE_TARGET_CPU "native (-march=native)")
  endif()
endif()
message(STATUS "Repose: host code compiled for the ${REPOSE_TARGET_CPU} CPU (REPOSE_NATIVE=${REPOSE_NATIVE})")

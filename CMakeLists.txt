cmake_minimum_required(VERSION 3.22)
# C for the runtime's C API test program (tests/runtime_c_api_check.c).
project(usvtune VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(USVTUNE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(USVTUNE_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(USVTUNE_BUILD_APPS "Build the usvtune command-line tool" ON)
# The Python module (python/, issue 14): on when Debian's pybind11-dev and
# python3-dev + python3-numpy are there, off otherwise. Off in the sanitizer
# build (.ci/run): an extension loaded into an uninstrumented python3 would
# need libasan preloaded.
# Debian's /usr/bin/python3 unless told otherwise (-DPython3_EXECUTABLE=…):
# a python3 first on PATH (pyenv, a venv) may lack numpy or the headers.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module NumPy QUIET)
set(PYBIND11_FINDPYTHON ON)  # reuse the Python3 found above
find_package(pybind11 CONFIG QUIET)
if(Python3_FOUND AND pybind11_FOUND)
  set(usvtune_python_default ON)
else()
  set(usvtune_python_default OFF)
endif()
option(USVTUNE_BUILD_PYTHON "Build the usvtune Python module (pybind11)" ${usvtune_python_default})
# Off by default, so that building needs no MPI: `mpirun -np N usvtune
# tune|verify|bench` then shares the work among N processes (mpi/). Only
# mpi/ and apps/ see it (no compile definition), so switching it on in a
# build tree recompiles those alone.
option(USVTUNE_WITH_MPI "Build the MPI scale-out (mpi/, usvtune under mpirun)" OFF)
option(USVTUNE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# Compile for the build machine's CPU (issue 12 point 4), so that the batched
# simulator's lanes (core/sim/lanes.h) are 4 doubles wide with AVX2 instead
# of SSE2's 2. The flags below leave the compiler only IEEE add, sub, mul,
# div and sqrt, which give the same bits at any vector width when the order
# of operations is the same (GCC does not reorder floating-point sums
# without -ffast-math), so a native build should compute a generic one's
# doubles in the step; tools/compare_native.sh checks that on the shipped
# configs. The observer design, where Eigen's order followed its packet
# width, now sums in a fixed order (core/estimation/fixed_order_expm.h), and
# every shipped command (simulate, tune, bench, verify, analyze, export,
# replay, identify) gives a generic build's bytes, the loop margins and
# identify's estimate included: Eigen itself is kept at SSE width (below).
# The native build once crashed and summed by heap address because
# Eigen vectorized with AVX (benchmarks/RESULTS.md, "h1-nativeon"); it now
# shows Eigen SSE only (the block below, "h1b-nativesse").
# On by default for source builds: outputs identical to a generic build
# (tools/compare_native.sh). -DUSVTUNE_NATIVE=OFF for a portable binary (a
# package, a cluster of mixed CPUs): a native one may not run on an older
# x86-64.
option(USVTUNE_NATIVE "Compile for the build machine's CPU (-march=native, without FMA)" ON)

if(USVTUNE_NATIVE)
  # Every target of this project (libraries, apps, tests, benchmarks): the
  # step loop is where the time goes (issue 12 point 4). Not PUBLIC on the
  # installed targets: a downstream build picks its own -march.
  # -mno-fma -mno-fma4: a fused a*b+c rounds once where the generic build
  # rounds twice. -ffp-contract=off alone is not enough: GCC 12's vectorizer
  # still forms vfmsubadd (in WaveTrain::Force, for one) when FMA is there.
  # -mno-avx512f: AVX-512F carries its own FMA instructions, and Eigen refuses
  # AVX-512 without -mfma (ConfigureVectorization.h, its bug 1638).
  add_compile_options(-march=native -mno-fma -mno-fma4 -mno-avx512f -ffp-contract=off)
  # Eigen sees SSE only: -U cancels GCC's built-in __AVX__/__AVX2__, so
  # Eigen's packets are 16 bytes as in the generic x86-64 build (and in
  # Debian's Ceres, whose inline Eigen templates are linked with ours), while
  # GCC still emits AVX for our own code (core/sim/lanes.h's vector types,
  # autovectorized loops; without -ffast-math no reassociation, so the same
  # bits). With AVX visible, Eigen 3.4 aligned fixed-size types and its heap
  # buffers to 32 bytes (EIGEN_DEFAULT_ALIGN_BYTES; its handmade aligned
  # malloc then meets Ceres's plain free: a double free), and its vectorized
  # reductions on dynamic data peeled by the runtime address mod 32, so a sum
  # depended on where the heap put a matrix (RESULTS.md, h1-native and
  # h1-nativeon). At SSE width Eigen's alignment and malloc assumptions are
  # generic x86-64's, so neither EIGEN_MAX_ALIGN_BYTES=16 nor
  # EIGEN_MALLOC_ALREADY_ALIGNED is needed any more. __FMA__ and __AVX512*__
  # are already absent (-mno-fma, -mno-avx512f). GCC 12's immintrin.h
  # defines the AVX intrinsics under target pragmas whatever __AVX__ says.
  add_compile_options(-U__AVX__ -U__AVX2__)
  # lanes.h's K = 4 (256-bit lanes) cannot test __AVX__ any more: ask the
  # compiler whether -march=native has AVX on this machine.
  include(CheckCXXSourceCompiles)
  set(CMAKE_REQUIRED_FLAGS "-march=native -mno-avx512f")
  check_cxx_source_compiles("#ifndef __AVX__\n#error no AVX\n#endif\nint main() { return 0; }"
    USVTUNE_NATIVE_HAS_AVX)
  unset(CMAKE_REQUIRED_FLAGS)
  if(USVTUNE_NATIVE_HAS_AVX)
    add_compile_definitions(USVTUNE_AVX_LANES=1)
  endif()
endif()

if(USVTUNE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  # Under ASan, Eigen stops trusting malloc's 16-byte alignment and
  # allocates with its own offset scheme, while Debian's prebuilt Ceres (no
  # ASan) uses plain malloc. Both define the same inline Eigen templates, the
  # linker keeps one copy, and a matrix allocated one way is freed the other
  # (an ASan bad-free inside ceres::Covariance). glibc's and ASan's malloc
  # both return 16-byte-aligned blocks on x86-64, so tell our code what
  # Ceres's already assumes.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED CONFIG)
find_package(NLopt REQUIRED CONFIG)
find_package(Ceres REQUIRED CONFIG)
find_package(nlohmann_json 3 REQUIRED CONFIG)
find_package(CLI11 REQUIRED CONFIG)
# Header only, for io/shortest_number.cc (its Dragonbox), never seen by users.
find_package(fmt 8 REQUIRED CONFIG)
find_package(Threads REQUIRED)
if(USVTUNE_WITH_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
endif()

function(usvtune_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
endfunction()

include(GNUInstallDirs)

# One library per part (README "Layout"): usvtune_library(<target> EXPORT
# <name> SOURCES … HEADERS … [PRIVATE_HEADERS …] LINKS …). Downstream code
# links usvtune::<name> and includes <usvtune/<folder>/<header>>; only
# HEADERS are installed. LINKS are PUBLIC: a part's headers include those
# of the parts it links. STD (default 20) is the C++ standard the part
# requires of its users (the runtime asks only for 17).
function(usvtune_library target)
  cmake_parse_arguments(ARG "" "EXPORT;STD" "SOURCES;HEADERS;PRIVATE_HEADERS;LINKS" ${ARGN})
  if(NOT ARG_STD)
    set(ARG_STD 20)
  endif()
  # Without sources: a header-only (INTERFACE) library.
  if(ARG_SOURCES)
    add_library(${target} ${ARG_SOURCES} ${ARG_HEADERS} ${ARG_PRIVATE_HEADERS})
    set(scope PUBLIC)
    usvtune_warnings(${target})
  else()
    add_library(${target} INTERFACE)
    set(scope INTERFACE)
  endif()
  add_library(usvtune::${ARG_EXPORT} ALIAS ${target})
  target_include_directories(${target} ${scope}
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
    # Installed headers include each other as "core/sim/x.h".
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/usvtune>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} ${scope} ${ARG_LINKS})
  target_compile_features(${target} ${scope} cxx_std_${ARG_STD})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${ARG_EXPORT})
  # The static libraries are linked into the Python module, a shared object.
  if(USVTUNE_BUILD_PYTHON AND ARG_SOURCES)
    set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  endif()
  install(TARGETS ${target} EXPORT usvtuneTargets)
  file(RELATIVE_PATH folder ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  install(FILES ${ARG_HEADERS} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/usvtune/${folder})
endfunction()

# In dependency order: each part links only parts above it.
add_subdirectory(runtime)
add_subdirectory(core)
add_subdirectory(analysis)
add_subdirectory(optimizers)
add_subdirectory(io)
add_subdirectory(testing)
if(USVTUNE_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(USVTUNE_WITH_MPI)
  add_subdirectory(mpi)
endif()
if(USVTUNE_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(USVTUNE_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(USVTUNE_BUILD_TESTS)
  find_package(GTest REQUIRED CONFIG)
  enable_testing()
  add_subdirectory(tests)
endif()

include(CMakePackageConfigHelpers)
install(EXPORT usvtuneTargets NAMESPACE usvtune:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/usvtune)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/usvtuneConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
# Every package the exported targets link, so that a downstream
# find_package(usvtune) resolves them (tests/package_consumer).
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/usvtuneConfig.cmake @ONLY CONTENT [=[
include(CMakeFindDependencyMacro)
find_dependency(Eigen3 3.3 CONFIG)
find_dependency(nlohmann_json 3 CONFIG)
find_dependency(NLopt CONFIG)
find_dependency(Ceres CONFIG)
find_dependency(Threads)
if(@USVTUNE_WITH_MPI@)
  find_dependency(MPI COMPONENTS CXX)
endif()
include(${CMAKE_CURRENT_LIST_DIR}/usvtuneTargets.cmake)
]=])
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/usvtuneConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/usvtuneConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/usvtune)

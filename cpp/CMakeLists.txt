# sphcore: the SPH solver as a plain C++ library (no Python); _core: its pybind11 module.
add_library(sphcore STATIC
  src/particles.cpp
  src/neighbor_search.cpp
  src/solver.cpp
  src/open_boundaries.cpp
)
target_include_directories(sphcore PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sphcore PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX)
# No -fassociative-math: with it the compiler may reorder a particle's sum over its neighbours
# (it vectorises the reduction once the pair loop is branch-free), and then results would hang
# on its choices; without it every sum runs in list order, which is what makes them the same on
# any thread count.
set(SPHSTUDY_CORE_FLAGS -O3 -Wall -Wextra -fno-math-errno -fno-trapping-math -fno-signed-zeros)
option(SPHSTUDY_NATIVE "Optimise for the building machine (-march=native)" ON)
if(SPHSTUDY_NATIVE)
  list(APPEND SPHSTUDY_CORE_FLAGS -march=native)
endif()
# The vector pair loops (simd.hpp) are compiled where the target has AVX-512 or AVX2; OFF keeps
# the scalar loops on any target (for comparisons).
option(SPHSTUDY_SIMD "Vector pair loops where the target has AVX2 or AVX-512" ON)
if(NOT SPHSTUDY_SIMD)
  list(APPEND SPHSTUDY_CORE_FLAGS -DSPHCORE_NO_SIMD)
endif()
target_compile_options(sphcore PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:${SPHSTUDY_CORE_FLAGS}>)

pybind11_add_module(_core
  bindings/module.cpp
  bindings/bind_particles.cpp
  bindings/bind_solver.cpp
)
target_link_libraries(_core PRIVATE sphcore)
install(TARGETS _core LIBRARY DESTINATION sphstudy)

# Build facts for benchmark records (sphstudy bench --record): commit, compiler, flags.
find_package(Git QUIET)
set(SPHSTUDY_GIT_COMMIT "unknown")
set(SPHSTUDY_GIT_DIRTY "None")
if(GIT_FOUND)
  execute_process(COMMAND "${GIT_EXECUTABLE}" rev-parse HEAD WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
                  OUTPUT_VARIABLE _commit OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _rc ERROR_QUIET)
  if(_rc EQUAL 0)
    set(SPHSTUDY_GIT_COMMIT "${_commit}")
    execute_process(COMMAND "${GIT_EXECUTABLE}" status --porcelain --untracked-files=no
                    WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}" OUTPUT_VARIABLE _status ERROR_QUIET)
    if(_status STREQUAL "")
      set(SPHSTUDY_GIT_DIRTY "False")
    else()
      set(SPHSTUDY_GIT_DIRTY "True")
    endif()
  endif()
endif()
string(TOUPPER "${CMAKE_BUILD_TYPE}" _build_type_upper)
string(REPLACE ";" " " SPHSTUDY_CORE_FLAGS_STR "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_build_type_upper}} ${SPHSTUDY_CORE_FLAGS}")
if(SPHSTUDY_NATIVE)
  set(SPHSTUDY_NATIVE_PY "True")
else()
  set(SPHSTUDY_NATIVE_PY "False")
endif()
configure_file(build_info.py.in "${CMAKE_CURRENT_BINARY_DIR}/_build_info.py" @ONLY)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/_build_info.py" DESTINATION sphstudy)

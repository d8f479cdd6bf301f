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
# (it vectorises the reduction once the pair loop is branch-free) and results hang on its
# choices; without it every sum runs in list order, the same on any thread count.
target_compile_options(sphcore PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-O3 -Wall -Wextra -fno-math-errno -fno-trapping-math -fno-signed-zeros>)
option(SPHSTUDY_NATIVE "Optimise for the building machine (-march=native)" ON)
if(SPHSTUDY_NATIVE)
  target_compile_options(sphcore PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-march=native>)
endif()

pybind11_add_module(_core
  bindings/module.cpp
  bindings/bind_particles.cpp
  bindings/bind_solver.cpp
)
target_link_libraries(_core PRIVATE sphcore)
install(TARGETS _core LIBRARY DESTINATION sphstudy)

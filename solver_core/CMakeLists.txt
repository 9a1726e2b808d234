# The kernel library builds without Python; only bindings/module.cpp sees pybind11.
file(GLOB KERNEL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(pedcert_kernel STATIC ${KERNEL_SOURCES})
target_include_directories(pedcert_kernel PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pedcert_kernel PUBLIC Eigen3::Eigen)
set_target_properties(pedcert_kernel PROPERTIES POSITION_INDEPENDENT_CODE ON)
# -ffp-contract=off: no fused multiply-adds, so a build with -march=native gives the portable bits.
target_compile_options(pedcert_kernel PRIVATE -Wall -Wextra -Wno-unused-parameter -ffp-contract=off)
if(OpenMP_CXX_FOUND)
  target_link_libraries(pedcert_kernel PUBLIC OpenMP::OpenMP_CXX)
  target_compile_definitions(pedcert_kernel PUBLIC PEDCERT_OPENMP=1)
endif()

pybind11_add_module(_core ${CMAKE_CURRENT_SOURCE_DIR}/bindings/module.cpp)
target_link_libraries(_core PRIVATE pedcert_kernel)
target_compile_definitions(_core PRIVATE PEDCERT_VERSION="${SKBUILD_PROJECT_VERSION}")
install(TARGETS _core DESTINATION pedcert)

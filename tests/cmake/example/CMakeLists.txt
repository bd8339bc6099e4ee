# A firmware-like program built against DMM the two ways docs/porting.md
# gives: DMM_USE=subdirectory (add_subdirectory of port/cmake) or
# DMM_USE=package (find_package of an installed DMM).  It has a C++
# translation unit, so it proves the headers are C++-safe and link.
cmake_minimum_required(VERSION 3.13)
project(dmm_example LANGUAGES C CXX)
set(DMM_USE "subdirectory" CACHE STRING "subdirectory or package")
if(DMM_USE STREQUAL "package")
  find_package(dmm REQUIRED)
else()
  add_subdirectory("${DMM_SOURCE_DIR}/port/cmake" dmm)
endif()
add_executable(example main.c muscle.cpp "${DMM_SOURCE_DIR}/port/baremetal/models/appendix_b_model.c")
target_include_directories(example PRIVATE "${DMM_SOURCE_DIR}/port/baremetal/models")
target_link_libraries(example PRIVATE dmm::dmm)

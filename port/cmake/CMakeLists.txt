# The DMM library for a CMake build (Zephyr, ESP-IDF, STM32Cube, a host
# program): add_subdirectory(path/to/dmm/port/cmake dmm), then link
# dmm::dmm (the runtime core and the tick API) and, if the firmware builds
# its model at start-up, dmm::build.  Generated model tables (dmmgen) are
# the application's own sources.  An installed DMM (make install) is found
# with find_package(dmm) instead: docs/porting.md.
cmake_minimum_required(VERSION 3.13)
project(dmm VERSION 0.3.0 LANGUAGES C)

get_filename_component(DMM_ROOT "${CMAKE_CURRENT_LIST_DIR}/../.." ABSOLUTE)
file(GLOB DMM_CORE_SOURCES "${DMM_ROOT}/core/*.c")
file(GLOB DMM_BUILDER_SOURCES "${DMM_ROOT}/core/builder/*.c")

# -ffp-contract=off keeps every target's results bit for bit the host's
# (GCC fuses a*b + c otherwise on Arm); C99 as the rest of the project.
set(DMM_FP_OPTIONS $<$<OR:$<C_COMPILER_ID:GNU>,$<C_COMPILER_ID:Clang>>:-ffp-contract=off>)

add_library(dmm STATIC ${DMM_CORE_SOURCES} "${DMM_ROOT}/port/baremetal/dmm_tick.c")
target_include_directories(dmm PUBLIC "${DMM_ROOT}/include" PRIVATE "${DMM_ROOT}/core")
target_compile_options(dmm PRIVATE ${DMM_FP_OPTIONS})
set_target_properties(dmm PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON)
find_library(DMM_LIBM m)
if(DMM_LIBM)
  target_link_libraries(dmm PUBLIC m)
endif()

add_library(dmm_build STATIC ${DMM_BUILDER_SOURCES})
target_include_directories(dmm_build PRIVATE "${DMM_ROOT}/core" "${DMM_ROOT}/core/builder")
target_compile_options(dmm_build PRIVATE ${DMM_FP_OPTIONS})
target_link_libraries(dmm_build PUBLIC dmm)
set_target_properties(dmm_build PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON)

add_library(dmm::dmm ALIAS dmm)
add_library(dmm::build ALIAS dmm_build)

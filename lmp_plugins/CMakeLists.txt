# floerheo LAMMPS plugins, built against the LAMMPS Python wheel.
#   cmake -S lmp_plugins -B build/lmp_plugins [-DLAMMPS_WHEEL_DIR=<site-packages>/lammps]
#   cmake --build build/lmp_plugins && cmake --install build/lmp_plugins
# The Makefile does this; the result lands in floerheo/lammps_plugins/, where the
# wheel's `lmp` finds it through the `lammps.plugins` entry point.
cmake_minimum_required(VERSION 3.16)
project(floerheo_lmp_plugins LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# The wheel's LAMMPS_Targets.cmake computes its install prefix as if it sat in
# <prefix>/lib/cmake/LAMMPS, but the wheel puts it in <prefix>/cmake/LAMMPS, so
# every imported path is one level off. A tree of links in the build folder
# gives the config the layout it expects; nothing in the wheel is changed.
if(NOT LAMMPS_WHEEL_DIR)
  execute_process(
    COMMAND python3 -c "import lammps, os; print(os.path.dirname(lammps.__file__))"
    OUTPUT_VARIABLE LAMMPS_WHEEL_DIR OUTPUT_STRIP_TRAILING_WHITESPACE)
endif()
if(NOT EXISTS "${LAMMPS_WHEEL_DIR}/cmake/LAMMPS/LAMMPSConfig.cmake")
  message(FATAL_ERROR "No LAMMPS wheel at '${LAMMPS_WHEEL_DIR}': pass -DLAMMPS_WHEEL_DIR=<site-packages>/lammps")
endif()
set(_shim "${CMAKE_BINARY_DIR}/lammps-prefix")
file(MAKE_DIRECTORY "${_shim}/lib/cmake")
foreach(_item lmp phana liblammps.so.0 include)
  file(CREATE_LINK "${LAMMPS_WHEEL_DIR}/${_item}" "${_shim}/${_item}" SYMBOLIC)
endforeach()
file(CREATE_LINK "${LAMMPS_WHEEL_DIR}/cmake/LAMMPS" "${_shim}/lib/cmake/LAMMPS" SYMBOLIC)
find_package(LAMMPS REQUIRED PATHS "${_shim}/lib/cmake/LAMMPS" NO_DEFAULT_PATH)

# LAMMPS warns when a plugin was built for another version string: take it from the
# wheel's package version (YYYY.M.D.update -> "D Mon YYYY", the form LAMMPS prints).
string(REPLACE "." ";" _v "${LAMMPS_VERSION}")
list(GET _v 0 _year)
list(GET _v 1 _month)
list(GET _v 2 _day)
set(_months Jan Feb Mar Apr May Jun Jul Aug Sep Oct Nov Dec)
math(EXPR _month_index "${_month} - 1")
list(GET _months ${_month_index} _month_name)
set(FLOERHEO_LAMMPS_VERSION "${_day} ${_month_name} ${_year}")
message(STATUS "floerheo plugins built for LAMMPS ${FLOERHEO_LAMMPS_VERSION} (wheel ${LAMMPS_VERSION})")

add_library(floerheoplugin MODULE floerheo_plugin.cpp fix_floe_drag.cpp fix_floe_remap_y.cpp fix_floe_nve2d.cpp fix_floe_plate.cpp pair_floe2d.cpp bond_floe_joint.cpp
            compute_floe_overlap.cpp compute_floe_contact_sums.cpp compute_floe_layer_sums.cpp)
target_link_libraries(floerheoplugin PRIVATE LAMMPS::lammps)
# The wheel's headers live in include/lammps and include each other without a prefix.
target_include_directories(floerheoplugin PRIVATE ${LAMMPS_INCLUDE_DIR}/lammps)
target_compile_definitions(floerheoplugin PRIVATE FLOERHEO_LAMMPS_VERSION="${FLOERHEO_LAMMPS_VERSION}")
# LAMMPS only auto-loads files whose name ends in plugin.so
set_target_properties(floerheoplugin PROPERTIES PREFIX "" SUFFIX ".so")

set(FLOERHEO_PLUGIN_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../floerheo/lammps_plugins"
    CACHE PATH "where the built plugins are installed")
install(TARGETS floerheoplugin LIBRARY DESTINATION ${FLOERHEO_PLUGIN_DIR})

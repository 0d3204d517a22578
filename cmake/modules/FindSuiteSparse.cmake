# SPDX-License-Identifier: BSD-3-Clause
#[=======================================================================[.rst:
FindSuiteSparse
---------------

Finds SuiteSparse 5.x (Debian 12 ships no CMake config for it) and defines
imported targets named like SuiteSparse 7's own config, so that consumers need
no change once they move to SuiteSparse >= 7:

``SuiteSparse::Config`` ``SuiteSparse::AMD`` ``SuiteSparse::CAMD``
``SuiteSparse::COLAMD`` ``SuiteSparse::CCOLAMD`` ``SuiteSparse::BTF``
``SuiteSparse::KLU`` ``SuiteSparse::CHOLMOD`` ``SuiteSparse::UMFPACK``

Components are requested with ``COMPONENTS``; dependencies between them
(KLU -> AMD COLAMD BTF, UMFPACK -> AMD CHOLMOD, CHOLMOD -> AMD CAMD COLAMD
CCOLAMD) are found and linked automatically.  Note the licences: UMFPACK and
supernodal CHOLMOD are GPL-2+, KLU and BTF LGPL-2.1+, AMD/CAMD/COLAMD BSD-3.

Result variables: ``SuiteSparse_FOUND``, ``SuiteSparse_VERSION``,
``SuiteSparse_<C>_FOUND``, ``SuiteSparse_INCLUDE_DIR``.
#]=======================================================================]

# SuiteSparse >= 7 ships its own per-component CMake configs.
find_package(SuiteSparse_config CONFIG QUIET)
if(SuiteSparse_config_FOUND)
  set(_kfb_ss_all_found TRUE)
  foreach(_c IN LISTS SuiteSparse_FIND_COMPONENTS)
    find_package(${_c} CONFIG QUIET)
    if(${_c}_FOUND)
      set(SuiteSparse_${_c}_FOUND TRUE)
    else()
      set(_kfb_ss_all_found FALSE)
    endif()
  endforeach()
  if(_kfb_ss_all_found)
    set(SuiteSparse_VERSION "${SuiteSparse_config_VERSION}")
    include(FindPackageHandleStandardArgs)
    find_package_handle_standard_args(SuiteSparse
      REQUIRED_VARS SuiteSparse_config_DIR VERSION_VAR SuiteSparse_VERSION HANDLE_COMPONENTS)
    return()
  endif()
endif()

find_path(SuiteSparse_INCLUDE_DIR NAMES SuiteSparse_config.h PATH_SUFFIXES suitesparse)
find_library(SuiteSparse_Config_LIBRARY NAMES suitesparseconfig)
mark_as_advanced(SuiteSparse_INCLUDE_DIR SuiteSparse_Config_LIBRARY)

if(SuiteSparse_INCLUDE_DIR AND EXISTS "${SuiteSparse_INCLUDE_DIR}/SuiteSparse_config.h")
  file(STRINGS "${SuiteSparse_INCLUDE_DIR}/SuiteSparse_config.h" _kfb_ss_version_lines
       REGEX "#define SUITESPARSE_(MAIN|SUB|SUBSUB)_VERSION")
  foreach(_part MAIN SUB SUBSUB)
    string(REGEX REPLACE ".*#define SUITESPARSE_${_part}_VERSION[ \t]+([0-9]+).*" "\\1"
           _kfb_ss_${_part} "${_kfb_ss_version_lines}")
  endforeach()
  set(SuiteSparse_VERSION "${_kfb_ss_MAIN}.${_kfb_ss_SUB}.${_kfb_ss_SUBSUB}")
endif()

if(SuiteSparse_INCLUDE_DIR AND SuiteSparse_Config_LIBRARY AND NOT TARGET SuiteSparse::Config)
  add_library(SuiteSparse::Config UNKNOWN IMPORTED)
  set_target_properties(SuiteSparse::Config PROPERTIES
    IMPORTED_LOCATION "${SuiteSparse_Config_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${SuiteSparse_INCLUDE_DIR}")
endif()

# Component -> (header, library, dependencies).
set(_kfb_ss_AMD_header amd.h)
set(_kfb_ss_CAMD_header camd.h)
set(_kfb_ss_COLAMD_header colamd.h)
set(_kfb_ss_CCOLAMD_header ccolamd.h)
set(_kfb_ss_BTF_header btf.h)
set(_kfb_ss_KLU_header klu.h)
set(_kfb_ss_KLU_deps AMD COLAMD BTF)
set(_kfb_ss_CHOLMOD_header cholmod.h)
set(_kfb_ss_CHOLMOD_deps AMD CAMD COLAMD CCOLAMD)
set(_kfb_ss_UMFPACK_header umfpack.h)
set(_kfb_ss_UMFPACK_deps AMD CHOLMOD)

# Dependencies first, so that their targets exist when a component links them.
set(_kfb_ss_todo "")
foreach(_c IN LISTS SuiteSparse_FIND_COMPONENTS)
  list(APPEND _kfb_ss_todo ${_kfb_ss_${_c}_deps})
  if(_c STREQUAL "UMFPACK")
    list(APPEND _kfb_ss_todo ${_kfb_ss_CHOLMOD_deps})
  endif()
  list(APPEND _kfb_ss_todo ${_c})
endforeach()
list(REMOVE_DUPLICATES _kfb_ss_todo)

foreach(_c IN LISTS _kfb_ss_todo)
  if(_c STREQUAL "Config")
    if(TARGET SuiteSparse::Config)
      set(SuiteSparse_Config_FOUND TRUE)
    endif()
    continue()
  endif()
  if(NOT DEFINED _kfb_ss_${_c}_header)
    set(SuiteSparse_${_c}_FOUND FALSE)
    continue()
  endif()
  string(TOLOWER "${_c}" _lower)
  find_path(SuiteSparse_${_c}_INCLUDE_DIR NAMES ${_kfb_ss_${_c}_header}
            HINTS "${SuiteSparse_INCLUDE_DIR}" PATH_SUFFIXES suitesparse)
  find_library(SuiteSparse_${_c}_LIBRARY NAMES ${_lower})
  mark_as_advanced(SuiteSparse_${_c}_INCLUDE_DIR SuiteSparse_${_c}_LIBRARY)
  set(SuiteSparse_${_c}_FOUND FALSE)
  if(SuiteSparse_${_c}_INCLUDE_DIR AND SuiteSparse_${_c}_LIBRARY AND TARGET SuiteSparse::Config)
    set(SuiteSparse_${_c}_FOUND TRUE)
    set(_deps SuiteSparse::Config)
    foreach(_d IN LISTS _kfb_ss_${_c}_deps)
      if(NOT SuiteSparse_${_d}_FOUND)
        set(SuiteSparse_${_c}_FOUND FALSE)
      endif()
      list(APPEND _deps SuiteSparse::${_d})
    endforeach()
    if(SuiteSparse_${_c}_FOUND AND NOT TARGET SuiteSparse::${_c})
      add_library(SuiteSparse::${_c} UNKNOWN IMPORTED)
      set_target_properties(SuiteSparse::${_c} PROPERTIES
        IMPORTED_LOCATION "${SuiteSparse_${_c}_LIBRARY}"
        INTERFACE_INCLUDE_DIRECTORIES "${SuiteSparse_${_c}_INCLUDE_DIR}"
        INTERFACE_LINK_LIBRARIES "${_deps}")
    endif()
  endif()
endforeach()

include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(SuiteSparse
  REQUIRED_VARS SuiteSparse_INCLUDE_DIR SuiteSparse_Config_LIBRARY
  VERSION_VAR SuiteSparse_VERSION
  HANDLE_COMPONENTS)

unset(_kfb_ss_todo)
unset(_kfb_ss_version_lines)

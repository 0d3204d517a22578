# SPDX-License-Identifier: BSD-3-Clause
# Build-time helpers (KFB_UNITY_BUILD, KFB_PRECOMPILE_HEADERS). On a two-core machine most of a
# fresh build is Eigen: parsing its headers (~3 s per translation unit) and instantiating the
# same dense kernels in every unit that uses them. Units compiled together instantiate them once.

# kfb_unity_group(target group sources...): compile `sources` of `target` as one unit.
function(kfb_unity_group target group)
  if(NOT KFB_UNITY_BUILD)
    return()
  endif()
  set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE GROUP)
  set_source_files_properties(${ARGN} TARGET_DIRECTORY ${target} PROPERTIES UNITY_GROUP ${group})
endfunction()

# kfb_precompile_headers(target headers...): parse these headers once for the whole target.
function(kfb_precompile_headers target)
  if(KFB_PRECOMPILE_HEADERS)
    target_precompile_headers(${target} PRIVATE ${ARGN})
  endif()
endfunction()

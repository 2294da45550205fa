# Stages in data-flow order: a stage may depend only on those before it and on core.
# Each folder owns its CMakeLists.txt; a stage that does not exist yet is skipped.
set(STEREOTRACK_STAGES core vision capture gpio track stereo calib body servo link render app)
foreach(stage IN LISTS STEREOTRACK_STAGES)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/CMakeLists.txt)
    add_subdirectory(${stage})
  endif()
endforeach()

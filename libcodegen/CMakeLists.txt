# The firmware's gain table (gmaw::codegen) and the pipeline that runs every
# tool in order (gmaw::pipeline).
add_subdirectory(codegen)
if(GMAW_BUILD_TOOLS)
  add_subdirectory(pipeline)
endif()

# gmaw::pipeline: the whole loop in order (measure, identify, design,
# generate, build the firmware, simulate the closed loop) and report.html.
gmaw_part(pipeline DEPENDS ident design codegen)
# The pipeline finds the shipped data and firmware template in the install
# tree, or else in this source tree.
set_source_files_properties(src/pipeline.cc PROPERTIES COMPILE_DEFINITIONS
  "GMAW_INSTALLED_DATA_DIR=\"${CMAKE_INSTALL_FULL_DATADIR}/gmaw\";GMAW_SOURCE_TREE_DIR=\"${GMAW_SOURCE_DIR}\"")

# gmaw::codegen: the firmware's gain table, rendered from the template in
# the firmware tree and filled from a design.json.
gmaw_part(codegen DEPENDS design)
# gmaw-codegen writes into this tree's firmware template unless told
# otherwise (--firmware DIR).
target_compile_definitions(gmaw_codegen PRIVATE
  GMAW_DEFAULT_FIRMWARE_DIR="${GMAW_SOURCE_DIR}/firmware_template")

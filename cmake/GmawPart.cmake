# gmaw_part(NAME [DEPENDS part...] [PUBLIC_LIBS lib...] [PRIVATE_LIBS lib...])
#
# One part of gmaw: a static library gmaw_NAME (alias gmaw::NAME) built from
# the .cc files in the calling folder's src/, with its public headers in
# include/gmaw/NAME/. DEPENDS names the parts it may include, and is the
# only way a part reaches another: docs/ARCHITECTURE.md draws the graph.
function(gmaw_part name)
  cmake_parse_arguments(PART "" "" "DEPENDS;PUBLIC_LIBS;PRIVATE_LIBS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
  add_library(gmaw_${name} ${sources})
  add_library(gmaw::${name} ALIAS gmaw_${name})
  target_include_directories(gmaw_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  set(depends "")
  foreach(part ${PART_DEPENDS})
    list(APPEND depends gmaw::${part})
  endforeach()
  target_link_libraries(gmaw_${name} PUBLIC ${depends} ${PART_PUBLIC_LIBS}
                                     PRIVATE ${PART_PRIVATE_LIBS})
  gmaw_warnings(gmaw_${name})
  install(TARGETS gmaw_${name})
endfunction()
